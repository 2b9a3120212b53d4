// wrong: shadow applied to ambient too: shadows are not black, the ambient term stays
fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return shadow_coeff * (ambient + diffuse + specular) + emission;
}
