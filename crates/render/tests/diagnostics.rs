//! Bad edits to the handout give a diagnostic on the right line of the student's file.
//! These run on the CPU: checking needs no device.

use shadelab_render::Lab;
use shadelab_render::shader::{Diagnostic, Stage};
use shadelab_render::workspace_root;
use std::path::{Path, PathBuf};

/// A copy of the handout in a fresh folder, with `edit` applied to one file.
struct Edited {
    root: PathBuf,
    /// The scratch folder `root` lies in, removed with it.
    _scratch: tempfile::TempDir,
}

impl Edited {
    fn new(tag: &str, from: &str, file: &str, edit: impl Fn(String) -> String) -> Self {
        let scratch = tempfile::tempdir().unwrap();
        let root = scratch.path().join(tag);
        std::fs::create_dir_all(root.join("shadow")).unwrap();
        for name in shadow_lab().files() {
            let text = std::fs::read_to_string(workspace_root().join(from).join("shadow").join(name)).unwrap();
            let text = if *name == file { edit(text) } else { text };
            std::fs::write(root.join("shadow").join(name), text).unwrap();
        }
        Self { root, _scratch: scratch }
    }

    fn diagnostics(&self) -> Vec<Diagnostic> {
        let set = match shadow_lab().load(&self.root) {
            Ok(set) => set,
            Err(d) => return d,
        };
        match Lab::from_name(&set.lab).unwrap().check(&set) {
            Ok(_) => Vec::new(),
            Err(d) => d,
        }
    }

    fn path(&self, file: &str) -> PathBuf {
        self.root.join("shadow").join(file)
    }
}

/// 1-based line of the first line containing `needle`.
fn line_of(path: &Path, needle: &str) -> u32 {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("{needle} not in {}", path.display())) as u32
        + 1
}

fn only(diagnostics: Vec<Diagnostic>) -> Diagnostic {
    assert_eq!(diagnostics.len(), 1, "expected one diagnostic, got {diagnostics:#?}");
    diagnostics.into_iter().next().unwrap()
}

#[test]
fn handout_and_solutions_check_clean() {
    for lab in Lab::ALL {
        for folder in ["shaders", "solutions"] {
            let set = lab.load(&workspace_root().join(folder)).unwrap();
            if let Err(d) = lab.check(&set) {
                panic!("{folder}/{}: {d:#?}", lab.name());
            }
        }
    }
}

#[test]
fn syntax_error_points_at_its_line() {
    let e = Edited::new("syntax", "shaders", "shadow.wgsl", |t| t.replace("return 1.0;\n}", "return 1.0\n}"));
    let d = only(e.diagnostics());
    assert_eq!(d.stage, Stage::Parse);
    assert_eq!(d.path, e.path("shadow.wgsl"));
    // naga reports the token after the missing semicolon: the closing brace's line.
    let line = line_of(&e.path("shadow.wgsl"), "return 1.0") + 1;
    assert_eq!(d.line, line, "{d}");
    assert!(d.to_string().starts_with(&format!("{}:{line}:", e.path("shadow.wgsl").display())), "{d}");
    assert!(d.rendered.contains(&format!("{line} │ }}")), "excerpt shows the source: {}", d.rendered);
}

#[test]
fn type_error_points_at_its_line() {
    let e = Edited::new("type", "shaders", "shadow.wgsl", |t| {
        t.replace(
            "    return vec3<f32>(0.0, 0.0, 0.0);",
            "    let wrong: f32 = light_clip.xy;\n    return vec3<f32>(0.0, 0.0, 0.0);",
        )
    });
    let d = only(e.diagnostics());
    assert_eq!(d.path, e.path("shadow.wgsl"));
    assert_eq!(d.line, line_of(&e.path("shadow.wgsl"), "let wrong: f32"), "{d}");
}

#[test]
fn error_in_light_camera_file_is_reported_once_in_that_file() {
    // light.wgsl is part of two modules (shadow-map pass and main pass); one diagnostic.
    let e = Edited::new("light", "shaders", "light.wgsl", |t| {
        t.replacen("    return mat4x4<f32>(", "    return undefined_thing * mat4x4<f32>(", 1)
    });
    let d = only(e.diagnostics());
    assert_eq!(d.path, e.path("light.wgsl"));
    assert_eq!(d.line, line_of(&e.path("light.wgsl"), "undefined_thing"));
    let column = std::fs::read_to_string(e.path("light.wgsl"))
        .unwrap()
        .lines()
        .nth(d.line as usize - 1)
        .unwrap()
        .find("undefined_thing")
        .unwrap() as u32
        + 1;
    assert_eq!(d.column, column, "{d}");
}

#[test]
fn missing_entry_point_names_it() {
    let e = Edited::new("entry", "shaders", "shadow.wgsl", |t| t.replace("fn fs_main(", "fn fs_mian("));
    let d = only(e.diagnostics());
    assert_eq!(d.stage, Stage::Interface);
    assert_eq!(d.path, e.path("shadow.wgsl"));
    assert!(d.message.contains("fs_main"), "{d}");

    // Present but without its stage attribute: point at the function.
    let e = Edited::new("attr", "shaders", "shadow.wgsl", |t| t.replace("@fragment\nfn fs_main(", "fn fs_main("));
    let d = only(e.diagnostics());
    assert_eq!(d.line, line_of(&e.path("shadow.wgsl"), "fn fs_main("), "{d}");
    assert!(d.message.contains("@fragment"), "{d}");
}

#[test]
fn wrong_binding_points_at_the_declaration() {
    let e = Edited::new("binding", "shaders", "shadow.wgsl", |t| {
        t.replace("@group(0) @binding(0) var<uniform> camera", "@group(0) @binding(9) var<uniform> camera")
    });
    let d = only(e.diagnostics());
    assert_eq!(d.stage, Stage::Interface);
    assert_eq!(d.line, line_of(&e.path("shadow.wgsl"), "@binding(9)"), "{d}");
    assert!(d.message.contains("@binding(9)"), "{d}");

    // The right slot, the wrong kind of resource.
    let e = Edited::new("kind", "solutions", "shadow.wgsl", |t| {
        t.replace("var shadow_map: texture_2d<f32>;", "var shadow_map: texture_depth_2d;").replace(
            "textureSampleLevel(shadow_map, shadow_sampler, coords.xy, 0.0).r",
            "textureSampleLevel(shadow_map, shadow_sampler, coords.xy, 0)",
        )
    });
    let d = only(e.diagnostics());
    assert_eq!(d.line, line_of(&e.path("shadow.wgsl"), "var shadow_map"), "{d}");
    assert!(d.message.contains("texture_2d<f32>"), "{d}");
}

#[test]
fn fragment_output_without_location_lands_on_the_function() {
    // naga gives this validation error no span at all.
    let e = Edited::new("location", "shaders", "shadow.wgsl", |t| {
        t.replace("fn fs_main(in: VertexOutput) -> @location(0) vec4<f32>", "fn fs_main(in: VertexOutput) -> vec4<f32>")
    });
    let d = only(e.diagnostics());
    assert_eq!(d.stage, Stage::Validate);
    assert_eq!(d.line, line_of(&e.path("shadow.wgsl"), "fn fs_main("), "{d}");
}

#[test]
fn unreadable_files_are_diagnostics_too() {
    let e = Edited::new("utf8", "shaders", "shadow.wgsl", |t| t);
    std::fs::write(e.path("shadow.wgsl"), b"fn f() {}\n\xff\xfe").unwrap();
    std::fs::remove_file(e.path("light.wgsl")).unwrap();
    let d = e.diagnostics();
    assert_eq!(d.len(), 2, "{d:#?}");
    assert!(d.iter().all(|d| d.stage == Stage::Load));
    assert!(d.iter().any(|d| d.path == e.path("light.wgsl") && d.message.contains("cannot read") && d.line == 1));
    // The first byte that is not UTF-8 is placed where it is.
    assert!(
        d.iter()
            .any(|d| d.path == e.path("shadow.wgsl") && d.message.contains("UTF-8") && (d.line, d.column) == (2, 1)),
        "{d:#?}"
    );
}

#[test]
fn an_array_past_wgsl_memory_limits_is_refused_at_its_declaration() {
    // 1024 x 16 bytes: twice what WGSL lets one function hold (lavapipe would take minutes
    // over a far larger one instead of refusing it).
    let e = Edited::new("memory", "solutions", "shadow.wgsl", |t| {
        t.replace(
            "    let ndc = light_clip.xyz / light_clip.w;",
            "    var table: array<vec4<f32>, 1024>;\n    let ndc = light_clip.xyz / light_clip.w + table[7].xyz;",
        )
    });
    let d = only(e.diagnostics());
    assert_eq!(d.stage, Stage::Validate);
    assert_eq!(d.line, line_of(&e.path("shadow.wgsl"), "var table"), "{d}");
    assert!(d.message.contains("16384 bytes") && d.message.contains("8192"), "{d}");
}

#[test]
fn a_statement_too_long_for_the_parser_is_refused_before_it_overflows_the_stack() {
    // 100 000 terms overflow an 8 MiB stack in naga's front end, which aborts the process.
    let e = Edited::new("long", "solutions", "shadow.wgsl", |t| {
        let terms = " + 0.0".repeat(100_000);
        t.replace(
            "    let ndc = light_clip.xyz / light_clip.w;",
            &format!("    let zero = 0.0{terms};\n    let ndc = light_clip.xyz / light_clip.w;"),
        )
    });
    let d = only(e.diagnostics());
    assert_eq!(d.stage, Stage::Parse);
    assert_eq!((d.line, d.column), (line_of(&e.path("shadow.wgsl"), "let zero"), 5), "{d}");
}

/// The same broken line saved as editors save it — LF, CRLF, UTF-8 with a byte-order mark,
/// UTF-16 with one — gives the same diagnostic, at the same line and column; unbroken, each
/// compiles.
#[test]
fn every_editor_encoding_reads_and_reports_alike() {
    type Save = fn(&str) -> Vec<u8>;
    let encodings: [(&str, Save); 4] = [
        ("lf", |t| t.as_bytes().to_vec()),
        ("crlf", |t| t.replace('\n', "\r\n").into_bytes()),
        ("bom", |t| [&[0xef, 0xbb, 0xbf][..], t.as_bytes()].concat()),
        ("utf16", |t| [0xff, 0xfe].into_iter().chain(t.encode_utf16().flat_map(u16::to_le_bytes)).collect()),
    ];
    let mut seen = Vec::new();
    for (name, encode) in encodings {
        let scratch = tempfile::tempdir().unwrap();
        let root = scratch.path().join(name);
        std::fs::create_dir_all(root.join("shadow")).unwrap();
        for file in shadow_lab().files() {
            let text = std::fs::read_to_string(workspace_root().join("shaders/shadow").join(file)).unwrap();
            std::fs::write(root.join("shadow").join(file), encode(&text)).unwrap();
        }
        let set = shadow_lab().load(&root).unwrap_or_else(|d| panic!("{name}: {d:?}"));
        assert!(Lab::from_name(&set.lab).unwrap().check(&set).is_ok(), "{name}: the handout compiles");
        let broken = std::fs::read_to_string(workspace_root().join("shaders/shadow/shadow.wgsl")).unwrap().replacen(
            "return vec4<f32>(0.0, 0.0, 0.0, 1.0);",
            "return vec4<f32>(0.0, 0.0, 0.0, 1.0) +;",
            1,
        );
        std::fs::write(root.join("shadow/shadow.wgsl"), encode(&broken)).unwrap();
        let set = shadow_lab().load(&root).unwrap();
        let d = only(Lab::from_name(&set.lab).unwrap().check(&set).err().unwrap_or_default());
        seen.push((name, d.line, d.column, d.message.clone()));
    }
    println!("{seen:?}");
    assert!(seen.iter().all(|s| (s.1, s.2, &s.3) == (seen[0].1, seen[0].2, &seen[0].3)), "{seen:?}");
}

/// The shadow lab, which these tests exercise.
fn shadow_lab() -> Lab {
    Lab::from_name("shadow").expect("the shadow lab is registered")
}
