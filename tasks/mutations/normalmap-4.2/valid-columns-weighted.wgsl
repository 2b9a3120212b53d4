// valid: the matrix product written out as a sum of the columns
fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    let n = 2.0 * texel - vec3<f32>(1.0);
    return normalize(tbn[0] * n.x + tbn[1] * n.y + tbn[2] * n.z);
}
