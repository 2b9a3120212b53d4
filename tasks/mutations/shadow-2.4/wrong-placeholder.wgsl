// wrong: the shadow coefficient is still the handout's placeholder (always lit)
fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    return 1.0;
}
