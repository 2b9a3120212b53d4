// wrong: the ray must be taken from eye space to world space with the inverse view matrix
fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    return eye_position;
}
