// valid: the product written out column by column
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return eye_to_light[0] * eye_position.x + eye_to_light[1] * eye_position.y + eye_to_light[2] * eye_position.z + eye_to_light[3] * eye_position.w;
}
