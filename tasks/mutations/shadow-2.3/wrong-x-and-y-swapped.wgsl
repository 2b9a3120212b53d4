// wrong: u comes from NDC x and v from NDC y
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return vec3<f32>(ndc.yx * vec2<f32>(0.5, -0.5) + vec2<f32>(0.5), ndc.z);
}
