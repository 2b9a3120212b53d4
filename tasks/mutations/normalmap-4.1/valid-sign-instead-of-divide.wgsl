// valid: only the directions of T and B matter, so the sign of the determinant does what the divide does
fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    let n = normalize(normal);
    let s = sign(duv_dx.x * duv_dy.y - duv_dx.y * duv_dy.x);
    let t = s * (dp_dx * duv_dy.y - dp_dy * duv_dx.y);
    let b = s * (dp_dy * duv_dx.x - dp_dx * duv_dy.x);
    let t_unit = normalize(t - dot(t, n) * n);
    return mat3x3<f32>(t_unit, sign(dot(cross(n, t_unit), b)) * cross(n, t_unit), n);
}
