// Hardware PCF: one compare through a linearly filtering comparison sampler, which blends the
// 0/1 results of the four nearest texels.
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }
    return textureSampleCompareLevel(shadow_map_depth, shadow_compare, coords.xy, coords.z - shadow.bias);
}
