// 5x5 percentage-closer filtering: 25 compares one texel apart.
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    for (var dy = -2; dy <= 2; dy++) {
        for (var dx = -2; dx <= 2; dx++) {
            sum += shadow_coefficient(vec3<f32>(coords.xy + vec2<f32>(f32(dx), f32(dy)) * texel, coords.z));
        }
    }
    return sum / 25.0;
}
