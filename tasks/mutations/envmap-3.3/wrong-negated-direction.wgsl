// wrong: look the direction itself up, not its opposite
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSample(environment, environment_sampler, -direction);
}
