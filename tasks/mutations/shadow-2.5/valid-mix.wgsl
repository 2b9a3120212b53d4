// valid: the same as a blend between the shadowed and the lit colour
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return mix(ambient + emission, ambient + diffuse + specular + emission, shadow_coeff);
}
