// wrong: the eye-space position must be transformed by the eye-to-light matrix
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return eye_position;
}
