// wrong: the terms are added: ambient + shadow * (diffuse + specular) + emission
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return max(ambient, shadow_coeff * (diffuse + specular)) + emission;
}
