// wrong: WebGPU's NDC depth is already in [0, 1]; the OpenGL mapping z * 0.5 + 0.5 is not needed
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return vec3<f32>(ndc.xy * vec2<f32>(0.5, -0.5) + vec2<f32>(0.5), ndc.z * 0.5 + 0.5);
}
