// One mip level from the one above it: each output texel is the box average of the 2 x 2
// texels it covers. Sampling the centre of that block with a linear filter averages them
// exactly (for even sizes; an odd size clamps its last column or row).

@group(0) @binding(0) var source: texture_2d<f32>;
@group(0) @binding(1) var linear: sampler;

@fragment
fn fs_downsample(in: FullscreenOutput) -> @location(0) vec4<f32> {
    return textureSampleLevel(source, linear, in.uv, 0.0);
}
