// wrong: the light clip position is still the handout's constant placeholder
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return vec4<f32>(0.0, 0.0, 0.0, 1.0);
}
