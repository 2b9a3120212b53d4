// wrong: the map's red and green channels swapped
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    return normalize(tbn * (texel.grb * 2.0 - 1.0));
}
