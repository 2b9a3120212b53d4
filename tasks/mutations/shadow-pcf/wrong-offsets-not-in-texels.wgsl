// wrong: the offsets must be one texel (1 / textureDimensions), not one whole texture-coordinate unit
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            sum += shadow_coefficient(vec3<f32>(coords.xy + vec2<f32>(f32(dx), f32(dy)), coords.z));
        }
    }
    return sum / 9.0;
}
