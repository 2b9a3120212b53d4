// wrong: the lookup direction is the reflected camera ray, not the surface normal
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    if !reflective {
        return ray;
    }
    return normalize(world_normal);
}
