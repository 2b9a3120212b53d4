// wrong: the direction's axes are swapped: pass it to textureSample as it is
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSample(environment, environment_sampler, direction.xzy);
}
