// Appended to the student's main shader for the shadow-term view: the same vertex shader, but
// the fragment shows only the shadow coefficient (white = lit, black = shadowed, grey = a PCF
// edge). The grader judges the shadow tasks on this image as well as on the final one.

@fragment
fn fs_shadow_term(in: VertexOutput) -> @location(0) vec4<f32> {
    return vec4<f32>(vec3<f32>(fragment_shadow(in.light_clip)), 1.0);
}
