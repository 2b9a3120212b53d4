//! Solutions and mistakes written the way students write them rather than the way the mutation
//! catalogue does, one per way a grader can go wrong on work nobody wrote down beforehand: a
//! helper type, a bias anywhere in the range the task allows, a valid interpolation order, a
//! lookup that ignores the lab's M key, two mistakes that draw the same picture, and a scene
//! edited between two gradings into one cache. Each is graded through the command, as an
//! instructor runs it.

mod common;

use common::copy_dir;
use shadelab_render::workspace_root;
use std::path::Path;
use std::process::Command;

fn scratch(name: &str) -> tempfile::TempDir {
    common::scratch(&format!("unwritten-{name}"))
}

/// A submission in a fresh folder: the reference with `function` in `lab/file` replaced by
/// `code` (which may declare more items after it).
fn submission(name: &str, file: &str, function: &str, code: &str) -> tempfile::TempDir {
    let dir = scratch(name);
    copy_dir(&workspace_root().join("solutions"), dir.path());
    let path = dir.path().join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let start = text.find(&format!("fn {function}(")).unwrap_or_else(|| panic!("no fn {function} in {file}"));
    // The function ends at the first line that is a lone `}` after its start.
    let end = start + text[start..].find("\n}\n").unwrap() + 3;
    std::fs::write(&path, format!("{}{code}\n{}", &text[..start], &text[end..])).unwrap();
    dir
}

/// Grades `dir` on `task` (hidden views too) with extra arguments; the report's task entry.
fn grade(dir: impl AsRef<Path>, task: &str, extra: &[&str]) -> serde_json::Value {
    let dir = dir.as_ref();
    let json = dir.join("report.json");
    let output = Command::new(env!("CARGO_BIN_EXE_shadelab-grade"))
        .arg(dir)
        .args(["--tasks", task, "--json"])
        .arg(&json)
        .args(extra)
        .output()
        .unwrap();
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&json)
            .unwrap_or_else(|e| panic!("no report ({e}): {}", String::from_utf8_lossy(&output.stderr))),
    )
    .unwrap();
    report["tasks"][0].clone()
}

fn passed(task: &serde_json::Value) -> bool {
    task["passed"] == true
}

/// The views a report's task entry failed, in order, each once (a view judged on two outputs
/// has an entry for each).
fn failing_views(task: &serde_json::Value) -> Vec<String> {
    let views = task["views"].as_array().unwrap();
    let mut names: Vec<String> =
        views.iter().filter(|v| v["passed"] == false).map(|v| v["view"].as_str().unwrap().to_owned()).collect();
    names.dedup();
    names
}

#[test]
fn a_task_function_with_its_own_struct_alias_and_constants_is_graded() {
    let dir = submission(
        "helpers",
        "shadow/shadow.wgsl",
        "shadow_coefficient",
        "fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    let probe = Probe(coords.xy, coords.z - shadow.bias);
    if !inside(probe.uv) || coords.z > FAR {
        return LIT;
    }
    let stored: Depth = textureSampleLevel(shadow_map, shadow_sampler, probe.uv, 0.0).r;
    return select(LIT, SHADOWED, probe.depth > stored);
}

alias Depth = f32;
struct Probe {
    uv: vec2<f32>,
    depth: Depth,
}
const LIT: f32 = 1.0;
const SHADOWED: f32 = 0.0;
override FAR: f32 = 1.0;

fn inside(uv: vec2<f32>) -> bool {
    return all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
}",
    );
    let task = grade(&dir, "shadow-2.4", &[]);
    assert!(passed(&task), "{task:#}");
}

#[test]
fn a_helper_named_like_the_frameworks_own_is_a_clear_error() {
    let dir = submission(
        "clash",
        "shadow/shadow.wgsl",
        "shade",
        "fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    return ambient + shadow_coeff * (diffuse + specular) + emission + DONT_CARE * 0.0;
}
const DONT_CARE: vec3<f32> = vec3<f32>(0.0);",
    );
    let task = grade(&dir, "shadow-2.5", &[]);
    let error = task["error"].as_str().unwrap_or_default();
    assert!(
        error.contains("`DONT_CARE`") && error.contains("shadow_term.wgsl") && error.contains("another name"),
        "{task:#}"
    );
}

/// The instructions allow any bias from 5e-4 to 3e-3; both ends pass, as does the scene's own
/// 0.001 between them, and values outside fail. Every bias is graded before the verdicts are
/// compared, so a failure names each one judged wrongly.
#[test]
fn any_bias_in_the_stated_range_passes_and_none_outside() {
    let with_bias = |name: &str, bias: &str| {
        submission(
            name,
            "shadow/shadow.wgsl",
            "shadow_coefficient",
            &format!(
                "fn shadow_coefficient(coords: vec3<f32>) -> f32 {{
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {{
        return 1.0;
    }}
    let stored = textureLoad(shadow_map, vec2<i32>(coords.xy * vec2<f32>(textureDimensions(shadow_map))), 0).r;
    return step(coords.z - {bias}, stored);
}}"
            ),
        )
    };
    let cases = [("0.0005", true), ("0.001", true), ("0.003", true), ("0.0002", false), ("0.008", false)];
    let wrong: Vec<String> = cases
        .iter()
        .filter_map(|&(bias, expected)| {
            let task = grade(with_bias(&format!("bias-{bias}"), bias), "shadow-2.4", &[]);
            (passed(&task) != expected).then(|| format!("bias {bias}: expected to pass: {expected}: {task:#}"))
        })
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Normalising the ray per vertex and interpolating the unit vectors is a valid order of
/// operations; the direction it gives differs from the reference's by hundredths of a degree.
#[test]
fn a_camera_ray_normalised_per_vertex_passes() {
    let dir = submission(
        "normalised-ray",
        "envmap/envmap.wgsl",
        "camera_ray_world",
        "fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    let r = mat3x3<f32>(inv_view[0].xyz, inv_view[1].xyz, inv_view[2].xyz);
    return normalize(r * eye_position);
}",
    );
    let task = grade(&dir, "envmap-3.1", &[]);
    assert!(passed(&task), "{task:#}");
    for view in task["views"].as_array().unwrap() {
        assert!(view["max_error"].as_f64().unwrap() < 0.5, "{view:#}");
    }
}

/// The same computation through other means than the reference's: the depth compare by the
/// comparison sampler (another texture type and sampler), PCF's taps through it too, the
/// texture-space step as one bias matrix before the division, and the tangent frame's B by
/// Gram-Schmidt rather than a cross product with a sign. Each passes its task.
#[test]
fn the_same_computation_by_other_means_passes() {
    let inside = "if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }";
    let cases = [
        (
            "compare-sampler",
            "shadow/shadow.wgsl",
            "shadow_coefficient",
            "shadow-2.4",
            format!(
                "fn shadow_coefficient(coords: vec3<f32>) -> f32 {{
    {inside}
    return textureSampleCompareLevel(shadow_map_depth, shadow_compare, coords.xy, coords.z - shadow.bias);
}}"
            ),
        ),
        (
            "compare-sampler-pcf",
            "shadow/shadow.wgsl",
            "shadow_coefficient_pcf",
            "shadow-pcf",
            format!(
                "fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {{
    {inside}
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map_depth));
    var sum = 0.0;
    for (var dy = -1.0; dy <= 1.0; dy += 1.0) {{
        for (var dx = -1.0; dx <= 1.0; dx += 1.0) {{
            let uv = coords.xy + vec2<f32>(dx, dy) * texel;
            sum += textureSampleCompareLevel(shadow_map_depth, shadow_compare, uv, coords.z - shadow.bias);
        }}
    }}
    return sum / 9.0;
}}"
            ),
        ),
        (
            "bias-matrix",
            "shadow/shadow.wgsl",
            "shadow_map_coords",
            "shadow-2.3",
            "fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let to_texture = mat4x4<f32>(
        vec4<f32>(0.5, 0.0, 0.0, 0.0),
        vec4<f32>(0.0, -0.5, 0.0, 0.0),
        vec4<f32>(0.0, 0.0, 1.0, 0.0),
        vec4<f32>(0.5, 0.5, 0.0, 1.0),
    );
    let t = to_texture * light_clip;
    return t.xyz / t.w;
}"
            .to_owned(),
        ),
        (
            "gram-schmidt-b",
            "normalmap/normalmap.wgsl",
            "tangent_frame",
            "normalmap-4.1",
            "fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    let det = duv_dx.x * duv_dy.y - duv_dx.y * duv_dy.x;
    let t = (dp_dx * duv_dy.y - dp_dy * duv_dx.y) / det;
    let b = (dp_dy * duv_dx.x - dp_dx * duv_dy.x) / det;
    let n = normalize(normal);
    let t_unit = normalize(t - n * dot(n, t));
    let b_unit = normalize(b - n * dot(n, b) - t_unit * dot(t_unit, b));
    return mat3x3<f32>(t_unit, b_unit, n);
}"
            .to_owned(),
        ),
    ];
    for (name, file, function, task, code) in cases {
        let dir = submission(name, file, function, &code);
        let report = grade(&dir, task, &[]);
        assert!(passed(&report), "{name}: {report:#}");
    }
}

/// Each task written once more the way a student might, none of it the catalogue's: a
/// general 4x4 inverse of the light's camera-to-world matrix, the eye-to-light product column
/// by column, a row vector times the transpose, `fma` for the texture-space step, a clamped
/// texel load with `step`, PCF's offsets from a constant array, the shade accumulated term by
/// term, the camera ray as a world position minus the eye's, the reflection written out on an
/// unnormalised ray, the tangent frame through the inverse of the 2x2 uv matrix, the decode
/// by `fma` without a normalise, and the specular power through `exp2` and `log2`. Each passes.
#[test]
fn more_ways_of_writing_each_task_pass() {
    let cases = [
        (
            "lookat-general-inverse",
            "shadow/light.wgsl",
            "light_view_matrix",
            "shadow-1.1",
            r#"fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let f = normalize(center - eye);
    let s = normalize(cross(f, up));
    let u = cross(s, f);
    let c = mat4x4<f32>(vec4<f32>(s, 0.0), vec4<f32>(u, 0.0), vec4<f32>(-f, 0.0), vec4<f32>(eye, 1.0));
    return inverse4(c);
}

fn inverse4(m: mat4x4<f32>) -> mat4x4<f32> {
    let a00 = m[0][0]; let a01 = m[0][1]; let a02 = m[0][2]; let a03 = m[0][3];
    let a10 = m[1][0]; let a11 = m[1][1]; let a12 = m[1][2]; let a13 = m[1][3];
    let a20 = m[2][0]; let a21 = m[2][1]; let a22 = m[2][2]; let a23 = m[2][3];
    let a30 = m[3][0]; let a31 = m[3][1]; let a32 = m[3][2]; let a33 = m[3][3];
    let b00 = a00 * a11 - a01 * a10;
    let b01 = a00 * a12 - a02 * a10;
    let b02 = a00 * a13 - a03 * a10;
    let b03 = a01 * a12 - a02 * a11;
    let b04 = a01 * a13 - a03 * a11;
    let b05 = a02 * a13 - a03 * a12;
    let b06 = a20 * a31 - a21 * a30;
    let b07 = a20 * a32 - a22 * a30;
    let b08 = a20 * a33 - a23 * a30;
    let b09 = a21 * a32 - a22 * a31;
    let b10 = a21 * a33 - a23 * a31;
    let b11 = a22 * a33 - a23 * a32;
    let det = b00 * b11 - b01 * b10 + b02 * b09 + b03 * b08 - b04 * b07 + b05 * b06;
    let inv = 1.0 / det;
    return mat4x4<f32>(
        vec4<f32>(a11 * b11 - a12 * b10 + a13 * b09, a02 * b10 - a01 * b11 - a03 * b09, a31 * b05 - a32 * b04 + a33 * b03, a22 * b04 - a21 * b05 - a23 * b03) * inv,
        vec4<f32>(a12 * b08 - a10 * b11 - a13 * b07, a00 * b11 - a02 * b08 + a03 * b07, a32 * b02 - a30 * b05 - a33 * b01, a20 * b05 - a22 * b02 + a23 * b01) * inv,
        vec4<f32>(a10 * b10 - a11 * b08 + a13 * b06, a01 * b08 - a00 * b10 - a03 * b06, a30 * b04 - a31 * b02 + a33 * b00, a21 * b02 - a20 * b04 - a23 * b00) * inv,
        vec4<f32>(a11 * b07 - a10 * b09 - a12 * b06, a00 * b09 - a01 * b07 + a02 * b06, a31 * b01 - a30 * b03 - a32 * b00, a20 * b03 - a21 * b01 + a22 * b00) * inv,
    );
}"#,
        ),
        (
            "eye-to-light-inverse-from-view",
            "shadow/light.wgsl",
            "eye_to_light_matrix",
            "shadow-2.1",
            r#"fn eye_to_light_matrix(light_view_projection: mat4x4<f32>, inv_camera_view: mat4x4<f32>) -> mat4x4<f32> {
    let world_from_eye = inv_camera_view;
    var result: mat4x4<f32>;
    for (var c = 0; c < 4; c++) {
        result[c] = light_view_projection * world_from_eye[c];
    }
    return result;
}"#,
        ),
        (
            "clip-row-vector",
            "shadow/shadow.wgsl",
            "light_clip_position",
            "shadow-2.2",
            r#"fn light_clip_position(eye_position: vec4<f32>, eye_to_light: mat4x4<f32>) -> vec4<f32> {
    return eye_position * transpose(eye_to_light);
}"#,
        ),
        (
            "coords-fma",
            "shadow/shadow.wgsl",
            "shadow_map_coords",
            "shadow-2.3",
            r#"fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let w = 1.0 / light_clip.w;
    let u = fma(light_clip.x * w, 0.5, 0.5);
    let v = fma(light_clip.y * w, -0.5, 0.5);
    return vec3<f32>(u, v, light_clip.z * w);
}"#,
        ),
        (
            "coefficient-clamped-load",
            "shadow/shadow.wgsl",
            "shadow_coefficient",
            "shadow-2.4",
            r#"fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    if any(clamp(coords.xy, vec2<f32>(0.0), vec2<f32>(1.0)) != coords.xy) {
        return 1.0;
    }
    let size = textureDimensions(shadow_map);
    let texel = min(vec2<u32>(coords.xy * vec2<f32>(size)), size - vec2<u32>(1u));
    let depth = textureLoad(shadow_map, texel, 0).x;
    return 1.0 - step(depth, coords.z - shadow.bias);
}"#,
        ),
        (
            "pcf-calls-with-array",
            "shadow/shadow.wgsl",
            "shadow_coefficient_pcf",
            "shadow-pcf",
            r#"const OFFSETS = array<vec2<f32>, 9>(
    vec2<f32>(-1.0, -1.0), vec2<f32>(0.0, -1.0), vec2<f32>(1.0, -1.0),
    vec2<f32>(-1.0, 0.0), vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0),
    vec2<f32>(-1.0, 1.0), vec2<f32>(0.0, 1.0), vec2<f32>(1.0, 1.0),
);

fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {
    let texel_size = vec2<f32>(1.0) / vec2<f32>(textureDimensions(shadow_map_depth));
    var visibility = 0.0;
    for (var i = 0; i < 9; i++) {
        visibility += shadow_coefficient(vec3<f32>(coords.xy + OFFSETS[i] * texel_size, coords.z));
    }
    return visibility / 9.0;
}"#,
        ),
        (
            "shade-separate",
            "shadow/shadow.wgsl",
            "shade",
            "shadow-2.5",
            r#"fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    var c = ambient;
    c += diffuse * shadow_coeff;
    c += specular * shadow_coeff;
    c += emission;
    return c;
}"#,
        ),
        (
            "ray-world-minus-eye",
            "envmap/envmap.wgsl",
            "camera_ray_world",
            "envmap-3.1",
            r#"fn camera_ray_world(eye_position: vec3<f32>, inv_view: mat4x4<f32>) -> vec3<f32> {
    let world = inv_view * vec4<f32>(eye_position, 1.0);
    let eye = inv_view * vec4<f32>(0.0, 0.0, 0.0, 1.0);
    return world.xyz - eye.xyz;
}"#,
        ),
        (
            "lookup-manual-formula-unnormalised-ray",
            "envmap/envmap.wgsl",
            "lookup_direction",
            "envmap-3.2",
            r#"fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    if (reflective) {
        let n = normalize(world_normal);
        return camera_ray - 2.0 * dot(n, camera_ray) * n;
    } else {
        return camera_ray;
    }
}"#,
        ),
        (
            "tbn-inverse-matrix",
            "normalmap/normalmap.wgsl",
            "tangent_frame",
            "normalmap-4.1",
            r#"fn tangent_frame(dp_dx: vec3<f32>, dp_dy: vec3<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, normal: vec3<f32>) -> mat3x3<f32> {
    // [dp_dx dp_dy] = [T B] * [duv_dx duv_dy]  =>  [T B] = [dp_dx dp_dy] * inverse(UV)
    let uv = mat2x2<f32>(duv_dx, duv_dy);
    let d = determinant(uv);
    let inv = mat2x2<f32>(vec2<f32>(uv[1][1], -uv[0][1]), vec2<f32>(-uv[1][0], uv[0][0])) * (1.0 / d);
    let t = dp_dx * inv[0][0] + dp_dy * inv[0][1];
    let b = dp_dx * inv[1][0] + dp_dy * inv[1][1];
    let n = normalize(normal);
    let tt = normalize(t - dot(t, n) * n);
    let bb = cross(n, tt) * sign(dot(cross(n, tt), b));
    return mat3x3<f32>(tt, bb, n);
}"#,
        ),
        (
            "normal-fma-decoded",
            "normalmap/normalmap.wgsl",
            "surface_normal",
            "normalmap-4.2",
            r#"fn surface_normal(tbn: mat3x3<f32>, texel: vec3<f32>) -> vec3<f32> {
    let t = fma(texel, vec3<f32>(2.0), vec3<f32>(-1.0));
    return tbn * t;
}"#,
        ),
        (
            "lit-exp2-log2",
            "normalmap/normalmap.wgsl",
            "lit_colour",
            "normalmap-4.3",
            r#"fn lit_colour(normal: vec3<f32>, to_light: vec3<f32>, to_eye: vec3<f32>) -> vec3<f32> {
    let m = object.material;
    let n = normalize(normal);
    let l = normalize(to_light);
    let e = normalize(to_eye);
    let d = max(dot(n, l), 0.0);
    let r = reflect(-l, n);
    let rd = max(dot(r, e), 0.0);
    let s = exp2(m.shininess * log2(rd));
    var c = clamp(light.ambient * m.ambient, vec3(0.0), vec3(1.0));
    c += clamp(d * light.diffuse * m.diffuse, vec3(0.0), vec3(1.0));
    c += clamp(s * light.specular * m.specular, vec3(0.0), vec3(1.0));
    return c + m.emission;
}"#,
        ),
    ];
    for (name, file, function, task, code) in cases {
        let report = grade(submission(name, file, function, code), task, &[]);
        assert!(passed(&report), "{name}: {report:#}");
    }
}

/// Reading level 0 explicitly ignores the lab's M key; views with mipmaps on catch it. The
/// task earns partial credit: the share of its views that pass, above 0 and below 1.
#[test]
fn a_lookup_that_ignores_mipmapping_fails() {
    let dir = submission(
        "level-zero",
        "envmap/envmap.wgsl",
        "environment_colour",
        "fn environment_colour(direction: vec3<f32>) -> vec4<f32> {
    let colour = textureSampleLevel(environment, environment_sampler, normalize(direction), 0.0);
    return colour;
}",
    );
    let task = grade(&dir, "envmap-3.3", &[]);
    assert!(!passed(&task), "{task:#}");
    let failing = failing_views(&task);
    assert!(!failing.is_empty() && failing.iter().all(|v| v.contains("mipmaps")), "{failing:?}");
    let mut views: Vec<&str> = task["views"].as_array().unwrap().iter().map(|v| v["view"].as_str().unwrap()).collect();
    views.dedup();
    assert!(failing.len() < views.len(), "some views pass: {failing:?} of {views:?}");
    let share = (views.len() - failing.len()) as f64 / views.len() as f64;
    let score = task["score"].as_f64().unwrap();
    assert!((score - share).abs() < 1e-9, "score {score}, the share of passing views {share}: {task:#}");
}

/// Two different mistakes that draw the same picture get a description of the picture, not
/// the name of one of them.
#[test]
fn a_picture_many_mistakes_draw_names_no_single_cause() {
    // The inverse of the view matrix: the light's camera-to-world transform.
    let dir = submission(
        "inverse-view",
        "shadow/light.wgsl",
        "light_view_matrix",
        "fn light_view_matrix(eye: vec3<f32>, center: vec3<f32>, up: vec3<f32>) -> mat4x4<f32> {
    let f = normalize(center - eye);
    let r = normalize(cross(f, up));
    let u = cross(r, f);
    return mat4x4<f32>(vec4<f32>(r, 0.0), vec4<f32>(u, 0.0), vec4<f32>(-f, 0.0), vec4<f32>(eye, 1.0));
}",
    );
    let task = grade(&dir, "shadow-1.1", &[]);
    assert!(!passed(&task));
    let diagnosis = &task["diagnosis"];
    assert_eq!(diagnosis["kind"], "observation", "{diagnosis:#}");
    assert!(diagnosis["observation"].as_str().unwrap().contains("depth map is empty"), "{diagnosis:#}");

    // Depth stored reversed: nothing is in shadow, as without the perspective divide.
    let dir = submission(
        "reversed-depth",
        "shadow/shadow.wgsl",
        "shadow_map_coords",
        "fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return vec3<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, 1.0 - ndc.z);
}",
    );
    let task = grade(&dir, "shadow-2.3", &[]);
    assert!(!passed(&task));
    let diagnosis = &task["diagnosis"];
    assert_eq!(diagnosis["kind"], "observation", "{diagnosis:#}");
    assert!(diagnosis["observation"].as_str().unwrap().contains("nothing is in shadow"), "{diagnosis:#}");
    let candidates: Vec<&str> =
        diagnosis["candidates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    assert!(candidates.len() >= 2 && candidates.iter().any(|c| c.contains("perspective divide")), "{candidates:?}");
}

/// A copy of the checkout's tasks, reference, assets and handout, to edit, and an empty cache
/// folder; `grade` with them as the root and the cache.
fn copied_root() -> (tempfile::TempDir, tempfile::TempDir) {
    let root = scratch("root");
    for folder in ["tasks", "solutions", "assets", "shaders"] {
        copy_dir(&workspace_root().join(folder), &root.path().join(folder));
    }
    (root, scratch("cache"))
}

/// Renders are cached by what determines them: a scene edited between two gradings into the
/// same cache folder is rendered anew, and so is one whose mesh changed. The scene edit moves
/// the figure: a student whose own render shows the moved scene passes only if the reference
/// is rendered anew too (a reference served from the cache would show the figure where it was).
#[test]
fn an_edited_scene_or_asset_is_rendered_anew_not_served_from_the_cache() {
    let (root, cache) = copied_root();
    let files = || std::fs::read_dir(cache.path()).unwrap().count();
    let args = ["--root", root.path().to_str().unwrap(), "--cache", cache.path().to_str().unwrap()];
    let run = |sub: &Path| grade(sub, "shadow-2.4", &args);

    // A student who hard-codes the scene's bias, 0.001.
    let student = submission(
        "hard-coded",
        "shadow/shadow.wgsl",
        "shadow_coefficient",
        "fn shadow_coefficient(coords: vec3<f32>) -> f32 {
    if any(coords.xy < vec2<f32>(0.0)) || any(coords.xy > vec2<f32>(1.0)) || coords.z > 1.0 {
        return 1.0;
    }
    let stored = textureSampleLevel(shadow_map, shadow_sampler, coords.xy, 0.0).r;
    return select(1.0, 0.0, coords.z - 0.001 > stored);
}",
    );
    assert!(passed(&run(student.path())));
    let first = files();
    assert!(first > 0, "the reference renders are kept");
    assert!(passed(&run(student.path())));
    assert_eq!(files(), first, "the same scene is served from the cache");

    // The instructor moves the figure (the scene alone; the task's manifest is unchanged).
    let scene = root.path().join("tasks/scenes/shadow.json");
    let text = std::fs::read_to_string(&scene).unwrap();
    let moved = text.replacen("\"translation\": [0.0, -1.5, 0.0] },", "\"translation\": [0.8, -1.5, 0.4] },", 1);
    assert_ne!(moved, text, "the figure's translation is in the scene");
    std::fs::write(&scene, moved).unwrap();
    let task = run(student.path());
    assert!(passed(&task), "the reference rendered anew in the edited scene: {task:#}");
    let second = files();
    assert!(second > first, "new renders for the new scene");

    // Any change to a mesh file's bytes changes the key too.
    let mesh = root.path().join("assets/meshes/plane.obj");
    let text = std::fs::read_to_string(&mesh).unwrap();
    std::fs::write(&mesh, format!("{text}# edited\n")).unwrap();
    run(student.path());
    assert!(files() > second, "new renders for the new mesh");
}

/// An edited reference (a function of `solutions/`) and an edited texture of `assets/`, in a
/// copied checkout graded twice into one cache, are rendered anew. The checkout's own
/// reference, graded as a student against the edited one, then fails (a render of the old
/// reference served from the cache would pass it); against the edited texture it passes
/// (its own renders read the new texture, and the reference's must too).
#[test]
fn an_edited_reference_or_texture_is_rendered_anew_not_served_from_the_cache() {
    let (root, cache) = copied_root();
    let files = || std::fs::read_dir(cache.path()).unwrap().count();
    let args = ["--root", root.path().to_str().unwrap(), "--cache", cache.path().to_str().unwrap()];
    let student = scratch("student");
    copy_dir(&workspace_root().join("solutions"), student.path());

    assert!(passed(&grade(student.path(), "envmap-3.1", &args)));
    let first = files();
    assert!(first > 0, "the reference renders are kept");
    let reference = root.path().join("solutions/envmap/envmap.wgsl");
    let text = std::fs::read_to_string(&reference).unwrap();
    let mirrored = text.replacen(
        "return rotation * eye_position;",
        "return rotation * (eye_position * vec3<f32>(-1.0, 1.0, 1.0));",
        1,
    );
    assert_ne!(mirrored, text, "the reference's camera ray is as the test expects");
    std::fs::write(&reference, mirrored).unwrap();
    let task = grade(student.path(), "envmap-3.1", &args);
    assert!(!passed(&task) && task["error"].is_null(), "the edited reference rendered anew: {task:#}");
    assert!(files() > first, "new renders for the edited reference");

    assert!(passed(&grade(student.path(), "normalmap-4.2", &args)));
    let second = files();
    // The normal map's red channel inverted: every perturbed normal leans the other way in x.
    let texture = root.path().join("assets/textures/bumps.png");
    let mut image = image::open(&texture).unwrap().to_rgb8();
    for pixel in image.pixels_mut() {
        pixel[0] = 255 - pixel[0];
    }
    image.save(&texture).unwrap();
    let task = grade(student.path(), "normalmap-4.2", &args);
    assert!(passed(&task), "the reference rendered anew with the edited texture: {task:#}");
    assert!(files() > second, "new renders for the edited texture");
}

/// Known mistakes written otherwise than the catalogue writes them are told their hint, and
/// only theirs; a mistake the catalogue does not know, whose picture says nothing in general,
/// gets no diagnosis at all.
#[test]
fn a_known_mistake_in_other_words_gets_exactly_its_hint() {
    let hint_of = |task: &str, name: &str| {
        let path = workspace_root().join("tasks/mutations").join(task).join(format!("{name}.wgsl"));
        let first = std::fs::read_to_string(path).unwrap().lines().next().unwrap().to_owned();
        first.trim_start_matches("// wrong:").trim().to_owned()
    };
    let cases = [
        (
            "shadow-2.3",
            "shadow/shadow.wgsl",
            "shadow_map_coords",
            "fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let p = light_clip.xyz * (1.0 / light_clip.w);
    return vec3<f32>(0.5 + 0.5 * p.x, 0.5 + 0.5 * p.y, p.z);
}",
            Some("wrong-v-not-flipped"),
        ),
        (
            "shadow-2.5",
            "shadow/shadow.wgsl",
            "shade",
            "fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {
    let lit = diffuse * shadow_coeff;
    return emission + ambient + lit + specular;
}",
            Some("wrong-diffuse-only"),
        ),
        (
            "envmap-3.2",
            "envmap/envmap.wgsl",
            "lookup_direction",
            "fn lookup_direction(camera_ray: vec3<f32>, world_normal: vec3<f32>, reflective: bool) -> vec3<f32> {
    let r = normalize(camera_ray);
    if reflective {
        return reflect(normalize(world_normal), r);
    }
    return r;
}",
            Some("wrong-reflect-arguments-swapped"),
        ),
        (
            "shadow-2.3",
            "shadow/shadow.wgsl",
            "shadow_map_coords",
            "fn shadow_map_coords(light_clip: vec4<f32>) -> vec3<f32> {
    let ndc = light_clip.xyz / light_clip.w;
    return vec3<f32>(0.5 - 0.5 * ndc.x, 0.5 - 0.5 * ndc.y, ndc.z);
}",
            None,
        ),
    ];
    for (k, (task, file, function, code, expected)) in cases.into_iter().enumerate() {
        let dir = submission(&format!("reworded-{k}"), file, function, code);
        let report = grade(&dir, task, &[]);
        assert!(!passed(&report), "{task} #{k}");
        match expected {
            Some(name) => assert_eq!(
                report["diagnosis"],
                serde_json::json!({"kind": "cause", "hint": hint_of(task, name)}),
                "{task} #{k}"
            ),
            None => assert!(report["diagnosis"].is_null(), "{task} #{k}: {:#}", report["diagnosis"]),
        }
    }
}

/// Task 2.5 scales the light by the coefficient and leaves emission alone. Two views show what
/// the lab's scene hides (its coefficients are 0 or 1, and no emissive surface is shadowed):
/// soft shadows, where PCF's coefficients lie between 0 and 1, and a glowing floor under the
/// figure's shadow. Mistakes only they show fail there and nowhere else; the formula
/// regrouped passes both.
#[test]
fn only_the_soft_shadow_and_glowing_floor_views_show_a_coefficient_misused() {
    let shade = |name: &str, body: &str| {
        submission(
            name,
            "shadow/shadow.wgsl",
            "shade",
            &format!(
                "fn shade(ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>, emission: vec3<f32>, shadow_coeff: f32) -> vec3<f32> {{
    {body}
}}"
            ),
        )
    };
    let soft = "soft shadows (PCF on), light at 100 degrees";
    let glowing = "a glowing floor under the shadow, light at 100 degrees";
    let cases = [
        ("regrouped", "return fma(vec3<f32>(shadow_coeff), diffuse + specular, ambient + emission);", vec![]),
        (
            "switch",
            "if shadow_coeff == 0.0 {
        return ambient + emission;
    }
    return ambient + diffuse + specular + emission;",
            vec![soft],
        ),
        ("squared", "return ambient + shadow_coeff * shadow_coeff * (diffuse + specular) + emission;", vec![soft]),
        ("emission-shadowed", "return ambient + shadow_coeff * (diffuse + specular + emission);", vec![glowing]),
    ];
    for (name, body, expected) in cases {
        let task = grade(shade(&format!("shade-{name}"), body), "shadow-2.5", &[]);
        assert_eq!(failing_views(&task), expected, "{name}: {task:#}");
        assert_eq!(passed(&task), expected.is_empty(), "{name}");
    }
}

/// PCF's texel size written for the lab's 1024 x 1024 map passes every view of that map; the
/// view with a 512 x 512 map shows the kernel half as wide, and only it fails. Snapping the
/// kernel's centre to its texel's centre reads the same texels, and passes.
#[test]
fn a_texel_size_written_for_the_labs_map_fails_only_with_another_map_size() {
    let pcf = |name: &str, texel: &str, centre: &str| {
        submission(
            name,
            "shadow/shadow.wgsl",
            "shadow_coefficient_pcf",
            &format!(
                "fn shadow_coefficient_pcf(coords: vec3<f32>) -> f32 {{
    let size = vec2<f32>(textureDimensions(shadow_map));
    let texel = {texel};
    let centre = {centre};
    var sum = 0.0;
    for (var dy = -1; dy <= 1; dy++) {{
        for (var dx = -1; dx <= 1; dx++) {{
            sum += shadow_coefficient(vec3<f32>(centre + vec2<f32>(f32(dx), f32(dy)) * texel, coords.z));
        }}
    }}
    return sum / 9.0;
}}"
            ),
        )
    };
    let snapped = grade(pcf("pcf-snapped", "1.0 / size", "(floor(coords.xy * size) + 0.5) / size"), "shadow-pcf", &[]);
    assert!(passed(&snapped), "{snapped:#}");
    let fixed = grade(pcf("pcf-fixed-texel", "vec2<f32>(1.0 / 1024.0)", "coords.xy"), "shadow-pcf", &[]);
    assert_eq!(failing_views(&fixed), ["a 512 x 512 shadow map, above the shadow, light at 100 degrees"], "{fixed:#}");
}
