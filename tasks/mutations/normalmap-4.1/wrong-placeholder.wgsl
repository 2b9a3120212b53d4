// wrong: the handout's placeholder
fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    let n = normalize(normal);
    let t = normalize(cross(vec3<f32>(0.0, 0.0, 1.0), n) + vec3<f32>(1e-4, 0.0, 0.0));
    return mat3x3<f32>(t, cross(n, t), n);
}
