// wrong: the light's view-projection is missing from the product
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return inv_camera_view;
}
