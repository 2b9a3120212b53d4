// wrong: the bias is far too large: the shadow detaches from its caster (peter-panning); use shadow.bias
fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }
    let stored = textureSampleLevel(shadow_map, shadow_sampler, coords.xy, 0).r;
    if coords.z - 0.02 > stored {
        return 0.0;
    }
    return 1.0;
}
