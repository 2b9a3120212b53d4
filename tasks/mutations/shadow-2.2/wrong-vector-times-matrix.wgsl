// wrong: `vector * matrix` multiplies by the transpose; transform the position as eye_to_light * eye_position
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return eye_position * eye_to_light;
}
