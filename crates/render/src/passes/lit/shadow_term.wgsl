// Appended to the student's main shader for the shadow-term view: the same vertex shader, but
// the fragment shows only the shadow coefficient (white = lit, black = shadowed, grey = a PCF
// edge). The grader judges the shadow tasks on this image as well as on the final one.

@fragment
fn fs_shadow_term(in: VertexOutput) -> @location(0) vec4<f32> {
    let coords = shadow_map_coords(in.light_clip);
    var shadow_coeff: f32;
    if shadow.pcf_enabled != 0u {
        shadow_coeff = shadow_coefficient_pcf(coords);
    } else {
        shadow_coeff = shadow_coefficient(coords);
    }
    return vec4<f32>(vec3<f32>(shadow_coeff), 1.0);
}
