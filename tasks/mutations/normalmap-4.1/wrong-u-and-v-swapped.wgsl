// wrong: the texture coordinates' u and v swapped in the solve
fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    let n = normalize(normal);
    let det = duv_dx.y * duv_dy.x - duv_dx.x * duv_dy.y;
    let t = (dp_dx * duv_dy.x - dp_dy * duv_dx.x) / det;
    let b = (dp_dy * duv_dx.y - dp_dx * duv_dy.y) / det;
    let t_unit = normalize(t - n * dot(n, t));
    var b_unit = cross(n, t_unit);
    if dot(b_unit, b) < 0.0 {
        b_unit = -b_unit;
    }
    return mat3x3<f32>(t_unit, b_unit, n);
}
