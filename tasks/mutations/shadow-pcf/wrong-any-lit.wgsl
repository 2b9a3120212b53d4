// wrong: the nine results are averaged, not combined with `any lit`
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            sum += shadow_coefficient(vec3<f32>(coords.xy + vec2<f32>(f32(dx), f32(dy)) * texel, coords.z));
        }
    }
    return min(sum, 1.0);
}
