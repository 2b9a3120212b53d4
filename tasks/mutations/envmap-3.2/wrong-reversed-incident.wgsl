// wrong: the incident ray points from the eye to the surface; do not negate it
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    if !reflective {
        return ray;
    }
    return reflect(-ray, normalize(world_normal));
}
