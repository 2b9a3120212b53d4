// valid: B made perpendicular to N and T by Gram-Schmidt too, which keeps it on B's side
fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    let n = normalize(normal);
    let det = duv_dx.x * duv_dy.y - duv_dx.y * duv_dy.x;
    let t = (dp_dx * duv_dy.y - dp_dy * duv_dx.y) / det;
    let b = (dp_dy * duv_dx.x - dp_dx * duv_dy.x) / det;
    let t_unit = normalize(t - n * dot(n, t));
    let b_unit = normalize(b - n * dot(n, b) - t_unit * dot(t_unit, b));
    return mat3x3<f32>(t_unit, b_unit, n);
}
