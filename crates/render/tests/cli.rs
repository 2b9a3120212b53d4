//! The `shadelab-render` command as a user runs it: exit codes, messages, output files.

use shadelab_render::workspace_root;
use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab-render"));
    command.args(args).current_dir(shadelab_render::workspace_root());
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().unwrap()
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("shadelab-cli-{}-{name}", std::process::id()))
}

#[test]
fn renders_a_png_of_the_requested_size() {
    let out = temp("ok.png");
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
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let image = image::open(&out).unwrap();
    assert_eq!((image.width(), image.height()), (64, 48));
    std::fs::remove_file(out).unwrap();
}

#[test]
fn broken_shaders_exit_1_with_editor_parsable_lines() {
    let dir = temp("broken");
    std::fs::create_dir_all(dir.join("shadow")).unwrap();
    let root = shadelab_render::workspace_root();
    for name in ["light.wgsl", "shadow.wgsl"] {
        std::fs::copy(root.join("shaders/shadow").join(name), dir.join("shadow").join(name)).unwrap();
    }
    let main = dir.join("shadow/shadow.wgsl");
    let text = std::fs::read_to_string(&main).unwrap().replacen("    return 1.0;", "    return 1.0 +;", 1);
    std::fs::write(&main, &text).unwrap();
    let line = text.lines().position(|l| l.contains("return 1.0 +;")).unwrap() + 1;

    let o = run(&["--shaders", dir.to_str().unwrap(), "--out", temp("never.png").to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    let expected = format!("{}:{line}:17: error: expected expression", main.display());
    assert!(stderr.lines().any(|l| l.starts_with(&expected)), "no `{expected}` in:\n{stderr}");
    assert!(!temp("never.png").exists(), "no image is written for broken shaders");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn no_adapter_names_the_fix() {
    // No Metal on Linux: the request finds no adapter at all.
    let o = run(&["--out", temp("none.png").to_str().unwrap()], &[("WGPU_BACKEND", "metal")]);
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
    let o = run(&["--plan", "--scene", "envmap", "--mipmaps", "true", "--anisotropy", "16"], &[]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), golden("envmap-mipmaps"));
}
