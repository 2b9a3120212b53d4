// wrong: the matrices are multiplied in the wrong order: first back to world space (inverse camera view), then the light's view-projection, so light_view_projection * inv_camera_view
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return inv_camera_view * light_view_projection;
}
