// The shadow-map pass: draws every shadow caster from the light's point of view into a depth
// texture. It uses the student's light_view_matrix (Task 1.1), so the depth map shows
// whatever that function computes.

@group(0) @binding(1) var<uniform> light: Light;
@group(1) @binding(0) var<uniform> object: Object;

@vertex
fn vs_depth(in: VertexInput) -> @builtin(position) vec4<f32> {
    let light_view = light_view_matrix(light.position, light.look_at, light.up);
    return light.projection * light_view * object.model * vec4<f32>(in.position, 1.0);
}

// Drawn on GL only, where a depth texture does not read as a float: the fragment's depth (what
// the depth test keeps) into the map's R32Float copy, which the lab's float reads take.
@fragment
fn fs_depth(@builtin(position) position: vec4<f32>) -> @location(0) f32 {
    return position.z;
}
