// wrong: the rotation is transposed: right, up and -forward are the rows of the view matrix, and WGSL builds matrices from columns
fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let forward = normalize(center - eye);
    let right = normalize(cross(forward, up));
    let true_up = cross(right, forward);
    return mat4x4<f32>(
        vec4<f32>(right, 0.0),
        vec4<f32>(true_up, 0.0),
        vec4<f32>(-forward, 0.0),
        vec4<f32>(-dot(right, eye), -dot(true_up, eye), dot(forward, eye), 1.0),
    );
}
