// valid: a bias of 0.0015, inside the documented range (5e-4 to 3e-3)
fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }
    let stored = textureSampleLevel(shadow_map, shadow_sampler, coords.xy, 0).r;
    if coords.z - 0.0015 > stored {
        return 0.0;
    }
    return 1.0;
}
