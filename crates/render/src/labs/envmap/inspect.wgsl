// The environment lab's pixel inspector: the values of Tasks 3.1 to 3.3 at the probed
// fragment, each from the student's own functions, written in the order `INSPECTED` in
// mod.rs names them. Composed after the main pass's files and passes/inspect/inspector_probe.wgsl.

// The cube face a direction selects (0..5: +X -X +Y -Y +Z -Z) and the face coordinates in
// [0, 1], by the selection table WebGPU and Vulkan share.
fn inspector_cube_face(d: vec3<f32>) -> vec3<f32> {
    let a = abs(d);
    var face: f32;
    var st: vec2<f32>;
    var major: f32;
    if a.x >= a.y && a.x >= a.z {
        major = a.x;
        if d.x >= 0.0 { face = 0.0; st = vec2<f32>(-d.z, -d.y); } else { face = 1.0; st = vec2<f32>(d.z, -d.y); }
    } else if a.y >= a.z {
        major = a.y;
        if d.y >= 0.0 { face = 2.0; st = vec2<f32>(d.x, d.z); } else { face = 3.0; st = vec2<f32>(d.x, -d.z); }
    } else {
        major = a.z;
        if d.z >= 0.0 { face = 4.0; st = vec2<f32>(d.x, -d.y); } else { face = 5.0; st = vec2<f32>(-d.x, -d.y); }
    }
    return vec3<f32>(face, st / major * 0.5 + 0.5);
}

@fragment
fn fs_inspect(in: VertexOutput) -> @location(0) vec4<f32> {
    let reflective = object.reflective != 0u;
    let direction = lookup_direction(in.camera_ray, in.world_normal, reflective);
    let colour = environment_colour(direction).rgb;
    let face = inspector_cube_face(direction);
    let size = f32(textureDimensions(environment).x);
    // The level an isotropic trilinear lookup reads: log2 of the texels one pixel spans.
    let footprint = max(length(dpdx(face.yz)), length(dpdy(face.yz))) * size;
    let level = clamp(log2(max(footprint, 1e-8)), 0.0, f32(textureNumLevels(environment) - 1u));

    if inspector_selects(in.clip_position) {
        inspector_probe.values[0] = vec4<f32>(in.camera_ray, 0.0);
        inspector_probe.values[1] = vec4<f32>(normalize(in.world_normal), 0.0);
        inspector_probe.values[2] = vec4<f32>(select(0.0, 1.0, reflective));
        inspector_probe.values[3] = vec4<f32>(direction, 0.0);
        inspector_probe.values[4] = vec4<f32>(face.x, floor(face.yz * size), 0.0);
        inspector_probe.values[5] = vec4<f32>(level);
        inspector_probe.values[6] = vec4<f32>(colour, 0.0);
        inspector_probe.hit = 1u;
    }
    return vec4<f32>(colour, 1.0);
}
