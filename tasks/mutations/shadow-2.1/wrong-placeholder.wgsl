// wrong: the eye-to-light matrix is still the handout's identity placeholder
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return mat4x4<f32>(vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 1.0, 0.0, 0.0), vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0));
}
