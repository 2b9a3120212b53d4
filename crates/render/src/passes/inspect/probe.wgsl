// The pixel inspector's buffer and the two fragment stages every lab's inspector uses. The
// inspector draws the scene twice, scissored to the pixel asked about, with no depth test:
// first `fs_inspector_depth` keeps the nearest depth of every fragment there, then the lab's
// `fs_inspect` writes its values from the fragment at that depth, the one the picture shows.
// (A depth test would not do: a fragment's writes to a buffer happen even when the test then
// rejects it.)

struct InspectorProbe {
    pixel: vec2<u32>,
    // The nearest fragment's depth, as bits (non-negative floats order as their bits do).
    depth: atomic<u32>,
    // Set to 1 when a fragment wrote the values.
    hit: u32,
    values: array<vec4<f32>, 24>,
}

@group(2) @binding(0) var<storage, read_write> inspector_probe: InspectorProbe;

fn inspector_covers(position: vec4<f32>) -> bool {
    return all(vec2<u32>(position.xy) == inspector_probe.pixel);
}

@fragment
fn fs_inspector_depth(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    if inspector_covers(position) {
        atomicMin(&inspector_probe.depth, bitcast<u32>(position.z));
    }
    return vec4<f32>(0.0);
}

// Whether this fragment is the one the picture shows at the probed pixel. The lab's
// `fs_inspect` computes every value first, in uniform control flow (derivatives and
// `textureSample` need it), and writes them only where this holds.
fn inspector_selects(position: vec4<f32>) -> bool {
    return inspector_covers(position) && bitcast<u32>(position.z) == atomicLoad(&inspector_probe.depth);
}
