// The shadow lab's pixel inspector: the values of Tasks 1.1 to 2.5 at the probed fragment,
// each from the student's own functions, written in the order `INSPECTED` in mod.rs names
// them. Composed after the main pass's files and passes/inspect/inspector_probe.wgsl.

@fragment
fn fs_inspect(in: VertexOutput) -> @location(0) vec4<f32> {
    let eye = vec4<f32>(in.eye_position, 1.0);
    let light_view = light_view_matrix(light.position, light.look_at, light.up);
    let eye_to_light = eye_to_light_matrix(light.projection * light_view, camera.inv_view);
    let coords = shadow_map_coords(in.light_clip);
    let size = vec2<i32>(textureDimensions(shadow_map));
    let texel = clamp(vec2<i32>(floor(coords.xy * vec2<f32>(size))), vec2<i32>(0), size - 1);
    let stored = textureLoad(shadow_map, texel, 0).r;
    let step = 1.0 / vec2<f32>(size);
    var taps: array<vec3<f32>, 3>;
    for (var row = 0; row < 3; row++) {
        for (var column = 0; column < 3; column++) {
            let offset = vec2<f32>(f32(column - 1), f32(row - 1)) * step;
            taps[row][column] = shadow_coefficient(vec3<f32>(coords.xy + offset, coords.z));
        }
    }
    let terms = phong(in.eye_position, in.eye_normal);
    let coefficient = fragment_shadow(in.light_clip);
    let colour = shade(terms.ambient, terms.diffuse, terms.specular, object.material.emission, coefficient);

    if inspector_selects(in.clip_position) {
        inspector_probe.values[0] = vec4<f32>(in.eye_position, 0.0);
        inspector_probe.values[1] = vec4<f32>(normalize(in.eye_normal), 0.0);
        inspector_probe.values[2] = light_view * camera.inv_view * eye;
        inspector_probe.values[3] = eye_to_light * eye;
        inspector_probe.values[4] = in.light_clip;
        inspector_probe.values[5] = vec4<f32>(coords, 0.0);
        inspector_probe.values[6] = vec4<f32>(vec2<f32>(texel), 0.0, 0.0);
        inspector_probe.values[7] = vec4<f32>(stored);
        inspector_probe.values[8] = vec4<f32>(shadow.bias);
        inspector_probe.values[9] = vec4<f32>(shadow_coefficient(coords));
        inspector_probe.values[10] = vec4<f32>(taps[0], 0.0);
        inspector_probe.values[11] = vec4<f32>(taps[1], 0.0);
        inspector_probe.values[12] = vec4<f32>(taps[2], 0.0);
        inspector_probe.values[13] = vec4<f32>(shadow_coefficient_pcf(coords));
        inspector_probe.values[14] = vec4<f32>(coefficient);
        inspector_probe.values[15] = vec4<f32>(terms.ambient, 0.0);
        inspector_probe.values[16] = vec4<f32>(terms.diffuse, 0.0);
        inspector_probe.values[17] = vec4<f32>(terms.specular, 0.0);
        inspector_probe.values[18] = vec4<f32>(colour, 0.0);
        inspector_probe.hit = 1u;
    }
    return vec4<f32>(colour, 1.0);
}
