// Environment-mapping lab: one shader draws both the sky sphere around the viewer (it shows
// the environment along the camera ray) and the chrome ship (it shows the environment along
// the camera ray mirrored about its surface). Types (Camera, Object, VertexInput) are declared
// in crates/render/src/passes/types.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;
// The star field: six faces, +X -X +Y -Y +Z -Z.
@group(0) @binding(1) var environment: texture_cube<f32>;
// Linear filtering; mipmapping and anisotropy as the lab's M and I keys set them.
@group(0) @binding(2) var environment_sampler: sampler;
@group(1) @binding(0) var<uniform> object: Object;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    // The camera ray in world space (Task 3.1), interpolated per fragment.
    @location(0) camera_ray: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    let eye_position = object.model_view * vec4<f32>(in.position, 1.0);
    let eye_normal = (object.normal_matrix * vec4<f32>(in.normal, 0.0)).xyz;

    var out: VertexOutput;
    out.clip_position = camera.projection * eye_position;
    out.camera_ray = camera_ray_world(eye_position.xyz, camera.inv_view);
    // The normal goes from eye space to world space the same way as the ray.
    out.world_normal = (camera.inv_view * vec4<f32>(eye_normal, 0.0)).xyz;
    return out;
}

// TASK 3.1: the camera ray in world space.
// In eye space the camera sits at the origin, so the eye-space position is the ray from the
// eye to the vertex. Take it to world space with the inverse view matrix; it is a direction,
// so only the 3 x 3 part applies (no translation).
fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    let rotation = mat3x3<f32>(inv_view[0].xyz, inv_view[1].xyz, inv_view[2].xyz);
    return rotation * eye_position;
}

// TASK 3.2: the direction to look the environment up in.
// The sky shows the environment along the camera ray itself; a reflective object (the ship)
// shows it along the camera ray reflected about the surface normal. Normalise both first.
fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let ray = normalize(camera_ray);
    if !reflective {
        return ray;
    }
    // A zero-length normal (a degenerate triangle) has no direction to mirror about: show
    // what is straight behind the surface rather than NaN.
    let length_squared = dot(world_normal, world_normal);
    if !(length_squared > 1e-12) {
        return ray;
    }
    return reflect(ray, world_normal * inverseSqrt(length_squared));
}

// TASK 3.3: look the direction up in the cube map.
fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    return textureSample(environment, environment_sampler, direction);
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    let direction = lookup_direction(in.camera_ray, in.world_normal, object.reflective != 0u);
    return vec4<f32>(environment_colour(direction).rgb, 1.0);
}
