// wrong: the shadow coefficient is not applied at all (the handout's placeholder)
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return ambient + diffuse + specular + emission;
}
