// valid: a cube lookup ignores the direction's length, so any positive multiple reads the same texel and level
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    let far = direction * 25.0;
    return textureSample(environment, environment_sampler, far);
}
