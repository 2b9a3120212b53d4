// valid: the position rebuilt with an explicit w = 1
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return eye_to_light * vec4<f32>(eye_position.xyz, 1.0);
}
