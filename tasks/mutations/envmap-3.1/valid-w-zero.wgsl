// valid: the inverse view applied to a direction (w = 0)
fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    return (inv_view * vec4<f32>(eye_position, 0.0)).xyz;
}
