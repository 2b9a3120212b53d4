// The normal-mapping lab's pixel inspector: the values of Tasks 4.1 to 4.3 at the probed
// fragment, each from the student's own functions, written in the order `INSPECTED` in
// mod.rs names them. Composed after the main pass's files and passes/inspect/inspector_probe.wgsl.

@fragment
fn fs_inspect(in: VertexOutput) -> @location(0) vec4<f32> {
    let tbn = tangent_frame(dpdx(in.eye_position), dpdy(in.eye_position), dpdx(in.uv), dpdy(in.uv), in.eye_normal);
    let texel = textureSample(normal_map, normal_sampler, in.uv).rgb;
    let normal = surface_normal(tbn, texel);
    let light_eye = (camera.view * vec4<f32>(light.position, 1.0)).xyz;
    let colour = lit_colour(normal, light_eye - in.eye_position, -in.eye_position);

    if inspector_selects(in.clip_position) {
        inspector_probe.values[0] = vec4<f32>(in.eye_position, 0.0);
        inspector_probe.values[1] = vec4<f32>(in.uv, 0.0, 0.0);
        inspector_probe.values[2] = vec4<f32>(normalize(in.eye_normal), 0.0);
        inspector_probe.values[3] = vec4<f32>(tbn[0], 0.0);
        inspector_probe.values[4] = vec4<f32>(tbn[1], 0.0);
        inspector_probe.values[5] = vec4<f32>(tbn[2], 0.0);
        inspector_probe.values[6] = vec4<f32>(texel, 0.0);
        inspector_probe.values[7] = vec4<f32>(normal, 0.0);
        inspector_probe.values[8] = vec4<f32>(colour, 0.0);
        inspector_probe.hit = 1u;
    }
    return vec4<f32>(colour, 1.0);
}
