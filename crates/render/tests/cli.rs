//! The `shadelab-render` command as a user runs it: exit codes, messages, output files.

use shadelab_render::workspace_root;
use std::process::{Command, Output};

fn run(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab-render"));
    command.args(args).current_dir(shadelab_render::workspace_root());
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().unwrap()
}

/// A fresh scratch folder for one test, removed with it.
fn scratch() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn renders_a_png_of_the_requested_size() {
    let scratch = scratch();
    let out = scratch.path().join("ok.png");
    let o = run(
        &[
            "--shaders",
            "solutions",
            "--time",
            "1",
            "--width",
            "64",
            "--height",
            "48",
            "--msaa",
            "1",
            "--png",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let image = image::open(&out).unwrap();
    assert_eq!((image.width(), image.height()), (64, 48));
}

#[test]
fn broken_shaders_exit_1_with_editor_parsable_lines() {
    let scratch = scratch();
    let dir = scratch.path().join("broken");
    std::fs::create_dir_all(dir.join("shadow")).unwrap();
    let root = shadelab_render::workspace_root();
    for name in ["light.wgsl", "shadow.wgsl"] {
        std::fs::copy(root.join("shaders/shadow").join(name), dir.join("shadow").join(name)).unwrap();
    }
    let main = dir.join("shadow/shadow.wgsl");
    let text = std::fs::read_to_string(&main).unwrap().replacen("    return 1.0;", "    return 1.0 +;", 1);
    std::fs::write(&main, &text).unwrap();
    let line = text.lines().position(|l| l.contains("return 1.0 +;")).unwrap() + 1;

    let o =
        run(&["--shaders", dir.to_str().unwrap(), "--png", scratch.path().join("never.png").to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    let expected = format!("{}:{line}:17: error: expected expression", main.display());
    assert!(stderr.lines().any(|l| l.starts_with(&expected)), "no `{expected}` in:\n{stderr}");
    assert!(!scratch.path().join("never.png").exists(), "no image is written for broken shaders");
}

#[test]
fn no_adapter_names_the_fix() {
    // No Metal on Linux: the request finds no adapter at all.
    let scratch = scratch();
    let o = run(&["--png", scratch.path().join("none.png").to_str().unwrap()], &[("WGPU_BACKEND", "metal")]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("apt-get install -y mesa-vulkan-drivers"), "{stderr}");
}

#[test]
fn setup_errors_exit_2() {
    let o = run(&["--scene", "no-such-scene"], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no-such-scene.json"));
    let o = run(&["--msaa", "3"], &[]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn plan_prints_the_golden_plans() {
    let golden = |name: &str| {
        std::fs::read_to_string(workspace_root().join("crates/render/tests/plans").join(format!("{name}.txt"))).unwrap()
    };
    let o = run(&["--plan"], &[]);
    assert!(o.status.success());
    assert_eq!(String::from_utf8_lossy(&o.stdout), golden("shadow-final"));
    let o = run(&["--plan", "--view", "depth-map"], &[]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), golden("shadow-depth-map"));
    // The manifests' spelling is taken too.
    let o = run(&["--plan", "--view", "shadow_term"], &[]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), golden("shadow-term"));
    let o = run(&["--plan", "--scene", "envmap", "--mipmaps", "--anisotropy", "16"], &[]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), golden("envmap-mipmaps"));
    // Of a pair of switches the last wins.
    let o = run(&["--plan", "--scene", "envmap", "--no-mipmaps", "--mipmaps", "--anisotropy", "16"], &[]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), golden("envmap-mipmaps"));
    let o = run(&["--plan", "--scene", "envmap", "--mipmaps", "--no-mipmaps"], &[]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), golden("envmap-final"));
}

/// The editor setup's build task (`.vscode/tasks.json`), run as VS Code runs it in a folder
/// with a broken save: its problem matcher finds the error at the student's line.
#[test]
fn the_editor_task_marks_the_error_at_the_students_line() {
    let root = workspace_root();
    let tasks: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join(".vscode/tasks.json")).unwrap()).unwrap();
    let task = tasks["tasks"].as_array().unwrap().iter().find(|t| t["group"]["isDefault"] == true).unwrap();
    let command = task["command"].as_str().unwrap();
    let args: Vec<&str> = command.split_once(" -- ").unwrap().1.split_whitespace().collect();
    let pattern = &task["problemMatcher"]["pattern"];
    let regex = regex::Regex::new(pattern["regexp"].as_str().unwrap()).unwrap();
    let group = |name: &str| pattern[name].as_u64().unwrap() as usize;

    let scratch = scratch();
    let folder = scratch.path().to_owned();
    for lab in ["shadow", "envmap", "normalmap"] {
        std::fs::create_dir_all(folder.join("shaders").join(lab)).unwrap();
        for entry in std::fs::read_dir(root.join("shaders").join(lab)).unwrap() {
            let from = entry.unwrap().path();
            std::fs::copy(&from, folder.join("shaders").join(lab).join(from.file_name().unwrap())).unwrap();
        }
    }
    let main = folder.join("shaders/envmap/envmap.wgsl");
    let text = std::fs::read_to_string(&main).unwrap();
    let line = text.lines().position(|l| l.starts_with("fn lookup_direction")).unwrap() + 2;
    let mut lines: Vec<&str> = text.lines().collect();
    lines.insert(line - 1, "    let broken: f32 = vec3<f32>(1.0);");
    std::fs::write(&main, lines.join("\n")).unwrap();

    let root_arg = root.display().to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_shadelab-render"))
        .args(&args)
        .args(["--root", &root_arg])
        .current_dir(&folder)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let output = String::from_utf8_lossy(&o.stderr);
    let problems: Vec<(String, usize)> = output
        .lines()
        .filter_map(|l| regex.captures(l))
        .map(|c| (c[group("file")].to_owned(), c[group("line")].parse().unwrap()))
        .collect();
    assert_eq!(problems, [("shaders/envmap/envmap.wgsl".to_owned(), line)], "{output}");
}
