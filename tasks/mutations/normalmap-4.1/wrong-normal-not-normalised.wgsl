// wrong: N left at its interpolated length (the floor's normal matrix scales it), so the map's z weighs wrongly
fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    let det = duv_dx.x * duv_dy.y - duv_dx.y * duv_dy.x;
    let t = (dp_dx * duv_dy.y - dp_dy * duv_dx.y) / det;
    let b = (dp_dy * duv_dx.x - dp_dx * duv_dy.x) / det;
    let n_unit = normalize(normal);
    let t_unit = normalize(t - n_unit * dot(n_unit, t));
    var b_unit = cross(n_unit, t_unit);
    if dot(b_unit, b) < 0.0 {
        b_unit = -b_unit;
    }
    return mat3x3<f32>(t_unit, b_unit, normal);
}
