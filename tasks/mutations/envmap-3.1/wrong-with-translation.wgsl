// wrong: the ray is a direction: use only the 3 x 3 part of the inverse view (w = 0), not the translation
fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    return (inv_view * vec4<f32>(eye_position, 1.0)).xyz;
}
