// valid: the product computed column by column
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return mat4x4<f32>(light_view_projection * inv_camera_view[0], light_view_projection * inv_camera_view[1], light_view_projection * inv_camera_view[2], light_view_projection * inv_camera_view[3]);
}
