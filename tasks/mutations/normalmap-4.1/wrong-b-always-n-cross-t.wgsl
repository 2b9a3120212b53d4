// wrong: B taken as N x T without looking at the side of the solved B (the floor's texture is mirrored)
fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    let n = normalize(normal);
    let det = duv_dx.x * duv_dy.y - duv_dx.y * duv_dy.x;
    let t = (dp_dx * duv_dy.y - dp_dy * duv_dx.y) / det;
    let t_unit = normalize(t - n * dot(n, t));
    return mat3x3<f32>(t_unit, cross(n, t_unit), n);
}
