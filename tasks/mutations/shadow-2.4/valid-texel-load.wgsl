// valid: the stored depth read with textureLoad at the texel under coords.xy
fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }
    let size = vec2<f32>(textureDimensions(shadow_map));
    let texel = vec2<i32>(min(coords.xy * size, size - 1.0));
    let stored = textureLoad(shadow_map, texel, 0).r;
    return select(1.0, 0.0, coords.z - shadow.bias > stored);
}
