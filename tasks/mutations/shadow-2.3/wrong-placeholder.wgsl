// wrong: the shadow-map coordinates are still the handout's constant placeholder
fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    return vec3<f32>(0.0, 0.0, 0.0);
}
