// wrong: missing perspective divide: divide light_clip.xyz by light_clip.w before mapping to texture space
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    return vec3<f32>(light_clip.xy * vec2<f32>(0.5, -0.5) + vec2<f32>(0.5), light_clip.z);
}
