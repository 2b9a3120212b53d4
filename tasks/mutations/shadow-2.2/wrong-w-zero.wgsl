// wrong: a position needs w = 1 to be translated; with w = 0 it is treated as a direction
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return eye_to_light * vec4<f32>(eye_position.xyz, 0.0);
}
