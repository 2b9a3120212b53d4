// wrong: the direction's y is flipped, which turns the sky upside down: look the direction up as it is
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSample(environment, environment_sampler, direction * vec3<f32>(1.0, -1.0, 1.0));
}
