// wrong: the given up vector is used as the view's up axis; re-orthogonalise it: true_up = cross(right, forward)
fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let forward = normalize(center - eye);
    let right = normalize(cross(forward, up));
    let true_up = normalize(up);
    return mat4x4<f32>(
        vec4<f32>(right.x, true_up.x, -forward.x, 0.0),
        vec4<f32>(right.y, true_up.y, -forward.y, 0.0),
        vec4<f32>(right.z, true_up.z, -forward.z, 0.0),
        vec4<f32>(-dot(right, eye), -dot(true_up, eye), dot(forward, eye), 1.0),
    );
}
