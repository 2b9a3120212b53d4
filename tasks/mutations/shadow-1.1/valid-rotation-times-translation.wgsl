// valid: a rotation matrix times a translation matrix, built separately
fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let forward = normalize(center - eye);
    let right = normalize(cross(forward, up));
    let true_up = cross(right, forward);
    let rotation = transpose(mat4x4<f32>(
        vec4<f32>(right, 0.0),
        vec4<f32>(true_up, 0.0),
        vec4<f32>(-forward, 0.0),
        vec4<f32>(0.0, 0.0, 0.0, 1.0),
    ));
    let translation = mat4x4<f32>(
        vec4<f32>(1.0, 0.0, 0.0, 0.0),
        vec4<f32>(0.0, 1.0, 0.0, 0.0),
        vec4<f32>(0.0, 0.0, 1.0, 0.0),
        vec4<f32>(-eye, 1.0),
    );
    return rotation * translation;
}
