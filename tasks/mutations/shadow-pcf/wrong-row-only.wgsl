// wrong: only one row of the neighbourhood is sampled; loop over dy as well
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    var sum = 0.0;
    for (var dx = -1; dx <= 1; dx++) {
        sum += shadow_coefficient(vec3<f32>(coords.xy + vec2<f32>(f32(dx), 0.0) * texel, coords.z));
    }
    return sum / 3.0;
}
