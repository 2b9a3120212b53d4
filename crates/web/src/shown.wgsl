// A picture copied to the canvas pixel for pixel: the viewport is the picture's place, and
// each fragment loads the texel under it.

@group(0) @binding(0) var picture: texture_2d<f32>;
// The picture's top left corner on the canvas, in pixels (.xy).
@group(0) @binding(1) var<uniform> origin: vec4<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle over the whole viewport.
    let corner = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

fn texel(at: vec4<f32>) -> vec4<f32> {
    let last = vec2<i32>(textureDimensions(picture)) - 1;
    return textureLoad(picture, clamp(vec2<i32>(floor(at.xy - origin.xy)), vec2<i32>(0), last), 0);
}

// A canvas that stores what it is given: the display values as they are.
@fragment
fn fs_display(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    return texel(at);
}

// An sRGB canvas, which encodes linear values: the display values decoded first.
@fragment
fn fs_linear(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let c = texel(at);
    let low = c.rgb / 12.92;
    let high = pow((c.rgb + 0.055) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(high, low, c.rgb <= vec3<f32>(0.04045)), c.a);
}
