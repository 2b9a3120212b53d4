// Shadow-mapping lab: the light's camera.
//
// These two functions are what the original lab computed on the host in JavaScript. Here they
// are WGSL, called by the shadow-map pass (Task 1.1) and by the main pass's vertex shader
// (Tasks 1.1 and 2.1). Types (Light, Camera, ...) are declared in
// crates/render/src/passes/types.wgsl.

// TASK 1.1: the light's view matrix.
// A look-at from the light's world position `eye` towards `center`, with the given `up`
// vector, as mat4.lookAt does: a right-handed view space whose -z axis points at `center`.
fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let forward = normalize(center - eye);
    var side = cross(forward, up);
    // A light straight above its target has `up` parallel to the view direction, and the
    // cross product vanishes; use the world axis least aligned with the view instead.
    if length(side) <= 1e-6 * length(up) {
        let a = abs(forward);
        var axis = vec3<f32>(0.0, 0.0, 1.0);
        if a.x <= a.y && a.x <= a.z {
            axis = vec3<f32>(1.0, 0.0, 0.0);
        } else if a.y <= a.z {
            axis = vec3<f32>(0.0, 1.0, 0.0);
        }
        side = cross(forward, axis);
    }
    let right = normalize(side);
    let true_up = cross(right, forward);
    // The rows of the rotation are right, up and -forward; WGSL matrices are built from columns.
    return mat4x4<f32>(
        vec4<f32>(right.x, true_up.x, -forward.x, 0.0),
        vec4<f32>(right.y, true_up.y, -forward.y, 0.0),
        vec4<f32>(right.z, true_up.z, -forward.z, 0.0),
        vec4<f32>(-dot(right, eye), -dot(true_up, eye), dot(forward, eye), 1.0),
    );
}

// TASK 2.1: the eye-to-light matrix.
// Takes a position in the camera's eye space to the light's clip space: back to world space
// with the inverse camera view, then through the light's view-projection. It is the same for
// every object, because both cameras see one world.
fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    return light_view_projection * inv_camera_view;
}
