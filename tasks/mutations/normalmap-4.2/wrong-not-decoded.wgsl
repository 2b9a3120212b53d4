// wrong: the texel used as it is, [0, 1] not mapped to [-1, 1]
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    return normalize(tbn * texel);
}
