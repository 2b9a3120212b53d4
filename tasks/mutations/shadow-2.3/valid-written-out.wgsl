// valid: the mapping written per component
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return vec3<f32>(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y, ndc.z);
}
