// wrong: reflect arguments swapped: reflect(incident, normal) takes the camera ray first
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    if !reflective {
        return ray;
    }
    return reflect(normalize(world_normal), ray);
}
