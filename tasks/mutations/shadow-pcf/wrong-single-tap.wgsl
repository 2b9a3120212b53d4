// wrong: no filtering: average the compare over the 3 x 3 neighbourhood
fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    return shadow_coefficient(coords);
}
