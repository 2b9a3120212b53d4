// Appended to the student's normal-mapping shader for the direction view: the same vertex
// shader, but the fragment shows the perturbed normal (Tasks 4.1 and 4.2) in eye space,
// normalised and unencoded: x, y, z in the red, green and blue channels of the float target.
// The grader judges the frame and the decoding on it in degrees.

@fragment
fn fs_direction(in: VertexOutput) -> @location(0) vec4<f32> {
    return vec4<f32>(normalize(fragment_normal(in)), 1.0);
}
