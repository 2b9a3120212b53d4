// wrong: no [-1, 1] -> [0, 1] mapping: NDC must be scaled by 0.5 and shifted by 0.5 to become texture coordinates
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return ndc;
}
