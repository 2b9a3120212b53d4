// valid: textureSampleBias with no bias picks the same level as textureSample
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSampleBias(environment, environment_sampler, direction, 0.0);
}
