// wrong: the perspective division happens per fragment (Task 2.3); dividing in the vertex shader interpolates the result wrongly across each triangle
fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    let clip = eye_to_light * eye_position;
    return vec4<f32>(clip.xyz / clip.w, 1.0);
}
