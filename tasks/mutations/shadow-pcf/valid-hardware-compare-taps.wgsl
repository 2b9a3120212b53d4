// valid: nine hardware compares (textureSampleCompareLevel) instead of calls to shadow_coefficient
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let uv = coords.xy + vec2<f32>(f32(dx), f32(dy)) * texel;
            if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) {
                sum += 1.0;
            } else {
                sum += textureSampleCompareLevel(shadow_map_depth, shadow_compare, uv, coords.z - shadow.bias);
            }
        }
    }
    return sum / 9.0;
}
