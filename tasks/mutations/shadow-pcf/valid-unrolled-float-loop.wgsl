// valid: the slides' float loop, counting shadowed taps
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var shadowed = 0.0;
    for (var dx = -1.0; dx <= 1.0; dx += 1.0) {
        for (var dy = -1.0; dy <= 1.0; dy += 1.0) {
            shadowed += 1.0 - shadow_coefficient(vec3<f32>(coords.xy + vec2<f32>(dx, dy) * texel, coords.z));
        }
    }
    return 1.0 - shadowed / 9.0;
}
