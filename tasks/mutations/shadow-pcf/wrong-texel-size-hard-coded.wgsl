// wrong: the texel size written as 1/1024, right for the lab's map alone: take it from textureDimensions(shadow_map), so the kernel stays one texel apart for any map size
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel = vec2<f32>(1.0 / 1024.0);
    var sum = 0.0;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let offset = vec2<f32>(f32(dx), f32(dy)) * texel;
            sum += shadow_coefficient(vec3<f32>(coords.xy + offset, coords.z));
        }
    }
    return sum / 9.0;
}
