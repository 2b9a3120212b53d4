// wrong: the handout's placeholder
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    return tbn[2];
}
