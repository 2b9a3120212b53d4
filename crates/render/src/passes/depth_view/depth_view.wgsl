// Debug view of the light's depth map, for checking Task 1: the (square) map is drawn as large
// as the viewport allows, centred, its depth turned back into distance from the light so that
// near is black and the far plane (where nothing was drawn) is white.

struct DepthView {
    near: f32,
    far: f32,
    aspect: f32,  // viewport width / height
}

@group(0) @binding(0) var depth_map: texture_depth_2d;
@group(0) @binding(1) var<uniform> params: DepthView;

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

// One triangle that covers the viewport.
@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> VertexOutput {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return VertexOutput(vec4<f32>(uv * vec2<f32>(2.0, -2.0) + vec2<f32>(-1.0, 1.0), 0.0, 1.0), uv);
}

@fragment
fn fs_depth_view(in: VertexOutput) -> @location(0) vec4<f32> {
    // Letterbox: stretch the centred uv so that the map stays square.
    let scale = max(vec2<f32>(params.aspect, 1.0 / params.aspect), vec2<f32>(1.0));
    let uv = (in.uv - 0.5) * scale + 0.5;
    if any(uv < vec2<f32>(0.0)) || any(uv >= vec2<f32>(1.0)) {
        discard;
    }
    let size = vec2<f32>(textureDimensions(depth_map));
    let texel = vec2<u32>(clamp(uv * size, vec2<f32>(0.0), size - 1.0));
    let depth = textureLoad(depth_map, texel, 0);
    // Invert the [0, 1] perspective depth: d = far (z - near) / (z (far - near)).
    let distance = params.near * params.far / (params.far - depth * (params.far - params.near));
    let shade = clamp((distance - params.near) / (params.far - params.near), 0.0, 1.0);
    return vec4<f32>(vec3<f32>(shade), 1.0);
}
