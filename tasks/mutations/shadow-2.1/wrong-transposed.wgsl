// wrong: the product is transposed
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return transpose(light_view_projection * inv_camera_view);
}
