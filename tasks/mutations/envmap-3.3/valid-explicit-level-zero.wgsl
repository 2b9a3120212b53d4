// valid: level 0 read explicitly (the lab's sampler without mipmaps reads level 0 anyway)
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSampleLevel(environment, environment_sampler, direction, 0.0);
}
