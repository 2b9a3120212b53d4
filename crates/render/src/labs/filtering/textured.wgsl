// The texture-filtering scene: the floor shows its texture unlit, so that what one sees is
// the sampler's work alone (mipmapping, anisotropy) and nothing of lighting.

struct TextureParams {
    uv_repeat: f32,
}

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var floor_texture: texture_2d<f32>;
@group(0) @binding(2) var floor_sampler: sampler;
@group(0) @binding(3) var<uniform> params: TextureParams;
@group(1) @binding(0) var<uniform> object: Object;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_textured(in: VertexInput) -> VertexOutput {
    return VertexOutput(camera.projection * object.model_view * vec4<f32>(in.position, 1.0), in.uv * params.uv_repeat);
}

@fragment
fn fs_textured(in: VertexOutput) -> @location(0) vec4<f32> {
    return vec4<f32>(textureSample(floor_texture, floor_sampler, in.uv).rgb, 1.0);
}
