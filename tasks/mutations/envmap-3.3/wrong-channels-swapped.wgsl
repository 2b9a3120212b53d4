// wrong: the colour channels are swapped
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSample(environment, environment_sampler, direction).bgra;
}
