// Shadow-mapping lab: the light's camera.
//
// These two functions are what the original lab computed on the host in JavaScript. Here they
// are WGSL, called by the shadow-map pass (Task 1.1) and by the main pass's vertex shader
// (Tasks 1.1 and 2.1). Types (Light, Camera, ...) are declared in
// crates/render/src/passes/types.wgsl.

// TASK 1.1: the light's view matrix.
// A look-at from the light's world position `eye` towards `center`, with the given `up`
// vector, as mat4.lookAt does: a right-handed view space whose -z axis points at `center`.
// Check it with the depth-map view: the figure must appear as the light sees it.
// Hint: build right = normalize(cross(forward, up)) and true_up = cross(right, forward); the
// rows of the rotation are right, true_up and -forward. WGSL matrices are built from columns.
fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    // Placeholder: the identity looks down -z from the origin and sees nothing.
    return mat4x4<f32>(
        vec4<f32>(1.0, 0.0, 0.0, 0.0),
        vec4<f32>(0.0, 1.0, 0.0, 0.0),
        vec4<f32>(0.0, 0.0, 1.0, 0.0),
        vec4<f32>(0.0, 0.0, 0.0, 1.0),
    );
}

// TASK 2.1: the eye-to-light matrix.
// Takes a position in the camera's eye space to the light's clip space: back to world space
// with the inverse camera view, then through the light's view-projection. It is the same for
// every object, because both cameras see one world.
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    // Placeholder: replace with the product of the two matrices (mind the order).
    return mat4x4<f32>(
        vec4<f32>(1.0, 0.0, 0.0, 0.0),
        vec4<f32>(0.0, 1.0, 0.0, 0.0),
        vec4<f32>(0.0, 0.0, 1.0, 0.0),
        vec4<f32>(0.0, 0.0, 0.0, 1.0),
    );
}
