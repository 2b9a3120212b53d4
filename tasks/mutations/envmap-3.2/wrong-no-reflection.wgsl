// wrong: the ship must show the reflected ray, not the ray itself
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    return normalize(camera_ray);
}
