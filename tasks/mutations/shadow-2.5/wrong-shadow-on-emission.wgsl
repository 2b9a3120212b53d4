// wrong: shadow applied to the emission too: a surface's own glow does not depend on the light, so it stays in shadow
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return ambient + shadow_coeff * (diffuse + specular + emission);
}
