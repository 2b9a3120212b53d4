// Appended to the student's main shader for the shadow-term view: the same vertex shader, but
// the fragment shows only the shadow coefficient — white lit, black shadowed, grey a PCF edge —
// where it matters. Where the surface faces away from the light (or grazes it: n.l < 0.1) the
// coefficient cannot change the picture, since diffuse and specular vanish there; those
// fragments show the "don't care" colour DONT_CARE instead, so that the view (and the grader,
// which judges the shadow tasks on it) ignores what the bias does on the terminator.

const DONT_CARE: vec3<f32> = vec3<f32>(0.25, 0.25, 1.0);

@fragment
fn fs_shadow_term(in: VertexOutput) -> @location(0) vec4<f32> {
    let light_eye = (camera.view * vec4<f32>(light.position, 1.0)).xyz;
    let facing = dot(normalize(in.eye_normal), normalize(light_eye - in.eye_position));
    if facing < 0.1 && object.receives_shadow != 0u {
        return vec4<f32>(DONT_CARE, 1.0);
    }
    return vec4<f32>(vec3<f32>(fragment_shadow(in.light_clip)), 1.0);
}
