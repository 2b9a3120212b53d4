// wrong: the transpose of the frame (eye space to tangent space) applied instead
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    return normalize(transpose(tbn) * (texel * 2.0 - 1.0));
}
