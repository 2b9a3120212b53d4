// wrong: the eye-space position must first go back to world space with the inverse camera view
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return light_view_projection;
}
