// wrong: the view matrix has no translation: move the light's position to the origin (the last column is -dot(axis, eye))
fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let forward = normalize(center - eye);
    let right = normalize(cross(forward, up));
    let true_up = cross(right, forward);
    return mat4x4<f32>(
        vec4<f32>(right.x, true_up.x, -forward.x, 0.0),
        vec4<f32>(right.y, true_up.y, -forward.y, 0.0),
        vec4<f32>(right.z, true_up.z, -forward.z, 0.0),
        vec4<f32>(0.0, 0.0, 0.0, 1.0),
    );
}
