// valid: mapped in clip space, then divided (the mapping is affine)
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let mapped = vec3<f32>(light_clip.xy * vec2<f32>(0.5, -0.5) + vec2<f32>(0.5) * light_clip.w, light_clip.z);
    return mapped / light_clip.w;
}
