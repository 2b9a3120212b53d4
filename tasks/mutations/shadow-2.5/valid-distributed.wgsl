// valid: the product distributed over the two terms
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return ambient + emission + shadow_coeff * diffuse + shadow_coeff * specular;
}
