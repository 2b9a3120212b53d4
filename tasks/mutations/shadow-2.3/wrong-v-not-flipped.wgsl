// wrong: texture v grows downwards in WebGPU: map NDC y with -0.5, not 0.5
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return vec3<f32>(ndc.xy * 0.5 + vec2<f32>(0.5), ndc.z);
}
