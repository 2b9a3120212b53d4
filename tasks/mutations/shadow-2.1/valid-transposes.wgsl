// valid: the same product written with transposes, (B^T A^T)^T = A B
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return transpose(transpose(inv_camera_view) * transpose(light_view_projection));
}
