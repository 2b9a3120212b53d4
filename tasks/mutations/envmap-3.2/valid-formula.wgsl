// valid: the reflection written out, r - 2 (n . r) n
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let r = normalize(camera_ray);
    if !reflective {
        return r;
    }
    let n = normalize(world_normal);
    return r - 2.0 * dot(n, r) * n;
}
