// wrong: the colour is still the handout's black placeholder
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(0.0, 0.0, 0.0, 1.0);
}
