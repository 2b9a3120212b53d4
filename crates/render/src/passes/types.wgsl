// Types shared by the passes of every lab. The renderer puts this file in front
// of the lab's shaders, so they can use these structs without declaring them. The host fills
// the uniform buffers with exactly this layout (see crates/render/src/passes/uniforms.rs).

struct Camera {
    view: mat4x4<f32>,        // world -> eye
    projection: mat4x4<f32>,  // eye -> clip ([0, 1] depth)
    inv_view: mat4x4<f32>,    // eye -> world
}

struct Light {
    position: vec3<f32>,      // world space, already animated for this frame
    look_at: vec3<f32>,       // world space point the light looks at
    up: vec3<f32>,            // up vector of the light camera
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    projection: mat4x4<f32>,  // the light camera: fovy 30 deg, aspect 1, near 2, far 20
}

struct ShadowParams {
    bias: f32,                // subtract from the fragment's light depth before comparing
    pcf_enabled: u32,         // 1 when the extra task's smooth shadows are switched on
    _pad: vec2<u32>,          // unused: WebGL2 binds uniform buffers in 16-byte steps
}

struct Material {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    emission: vec3<f32>,
    shininess: f32,
}

struct Object {
    model: mat4x4<f32>,          // object -> world
    model_view: mat4x4<f32>,     // object -> eye
    normal_matrix: mat4x4<f32>,  // inverse transpose of model_view (upper 3x3)
    material: Material,
    receives_shadow: u32,        // 0: the renderer ignores the shadow coefficient for it
    reflective: u32,             // 1: mirrors the environment (environment-mapping lab)
}

struct VertexInput {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
}
