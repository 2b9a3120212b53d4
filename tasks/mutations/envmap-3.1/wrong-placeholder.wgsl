// wrong: the camera ray is still the handout's constant placeholder
fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    return vec3<f32>(0.0, 0.0, 1.0);
}
