// Debug view of the light's depth map, for checking Task 1: the (square) map is drawn as large
// as the viewport allows, centred, its depth turned back into distance from the light so that
// near is black and the far plane (where nothing was drawn) is white.

struct DepthView {
    near: f32,
    far: f32,
    // Where the target's top-left pixel lies in the whole picture (0, 0 unless the request
    // crops), and the whole picture's size, in pixels (its aspect ratio letterboxes the map).
    origin: vec2<f32>,
    size: vec2<f32>,
    // Unused: WebGL2 binds uniform buffers in 16-byte steps.
    _pad: vec2<f32>,
}

@group(0) @binding(0) var depth_map: texture_2d<f32>;
@group(0) @binding(1) var<uniform> params: DepthView;

@fragment
fn fs_depth_view(in: FullscreenOutput) -> @location(0) vec4<f32> {
    // Letterbox: stretch the centred uv so that the map stays square.
    let aspect = params.size.x / params.size.y;
    let scale = max(vec2<f32>(aspect, 1.0 / aspect), vec2<f32>(1.0));
    // From the pixel's centre, exact in floats, so a part of the picture shows its pixels.
    let uv = ((in.position.xy + params.origin) / params.size - 0.5) * scale + 0.5;
    if any(uv < vec2<f32>(0.0)) || any(uv >= vec2<f32>(1.0)) {
        discard;
    }
    let size = vec2<f32>(textureDimensions(depth_map));
    let texel = vec2<u32>(clamp(uv * size, vec2<f32>(0.0), size - 1.0));
    let depth = textureLoad(depth_map, texel, 0).r;
    // Invert the [0, 1] perspective depth: d = far (z - near) / (z (far - near)).
    let distance = params.near * params.far / (params.far - depth * (params.far - params.near));
    let shade = clamp((distance - params.near) / (params.far - params.near), 0.0, 1.0);
    return vec4<f32>(vec3<f32>(shade), 1.0);
}
