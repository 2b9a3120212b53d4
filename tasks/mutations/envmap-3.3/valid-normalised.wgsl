// valid: the direction normalised first (a cube lookup ignores its length)
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSample(environment, environment_sampler, normalize(direction));
}
