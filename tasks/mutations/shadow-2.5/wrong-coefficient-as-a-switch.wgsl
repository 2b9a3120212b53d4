// wrong: the shadow coefficient used as a switch: with soft shadows (PCF) it lies between 0 and 1 in the penumbra and scales the diffuse and specular terms
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    if shadow_coeff < 0.5 {
        return ambient + emission;
    }
    return ambient + diffuse + specular + emission;
}
