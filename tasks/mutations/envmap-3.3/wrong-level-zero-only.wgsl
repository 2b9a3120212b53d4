// wrong: the lookup reads mip level 0 only, so the lab's M key (mipmapping) has no effect: sample with textureSample, which picks the level
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSampleLevel(environment, environment_sampler, direction, 0.0);
}
