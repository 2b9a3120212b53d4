// Appended to the student's environment shader for the direction view: the same vertex
// shader, but the fragment shows the direction the environment is looked up in (Tasks 3.1 and
// 3.2), normalised (a cube lookup ignores length) and unencoded: x, y, z in the red, green and
// blue channels of the float target, negative values included. The grader judges the
// environment tasks on it in degrees, so the star field's sparse bright stars cannot turn a
// sub-pixel change of direction into a large picture difference.

@fragment
fn fs_direction(in: VertexOutput) -> @location(0) vec4<f32> {
    let direction = lookup_direction(in.camera_ray, in.world_normal, object.reflective != 0u);
    return vec4<f32>(normalize(direction), 1.0);
}
