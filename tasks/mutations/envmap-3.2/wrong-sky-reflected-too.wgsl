// wrong: only the reflective ship reflects; the sky shows the environment along the camera ray itself
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    return reflect(normalize(camera_ray), normalize(world_normal));
}
