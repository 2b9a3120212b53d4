// valid: both directions computed and one selected
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    return select(ray, reflect(ray, normalize(world_normal)), reflective);
}
