// valid: texel - 0.5 is half of texel * 2 - 1, the same direction
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    return tbn * (texel - vec3<f32>(0.5));
}
