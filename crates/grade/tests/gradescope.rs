//! The Gradescope kit as Gradescope runs it: the zip's `run_autograder` against a folder laid
//! out like `/autograder`, for a correct upload (flat), a wrong one (in lab folders), a broken
//! one and one that never finishes; every results.json checked against the specification.

mod common;

use common::{conforms, copy_dir};
use shadelab_render::workspace_root;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The entries of a zip with stored entries (what the kit writes), by name.
fn entries(zip: &[u8]) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut at = 0;
    let u16_at = |i: usize| u16::from_le_bytes([zip[i], zip[i + 1]]) as usize;
    let u32_at = |i: usize| u32::from_le_bytes(zip[i..i + 4].try_into().unwrap()) as usize;
    while u32_at(at) == 0x0403_4b50 {
        assert_eq!(u16_at(at + 8), 0, "stored");
        let (size, name_len, extra) = (u32_at(at + 18), u16_at(at + 26), u16_at(at + 28));
        let name = String::from_utf8(zip[at + 30..at + 30 + name_len].to_vec()).unwrap();
        let start = at + 30 + name_len + extra;
        out.insert(name, zip[start..start + size].to_vec());
        at = start + size;
    }
    assert_eq!(u32_at(at), 0x0201_4b50, "the central directory follows the entries");
    out
}

/// Runs the kit's `run_autograder` on `upload` in a fresh folder laid out like /autograder.
fn run(script: &Path, base: &Path, name: &str, upload: impl Fn(&Path), timeout: u64) -> serde_json::Value {
    let dir = base.join(name);
    std::fs::create_dir_all(dir.join("submission")).unwrap();
    upload(&dir.join("submission"));
    let status = Command::new("bash")
        .arg(script)
        .args(["--tasks", "shadow-2.4,envmap-3.1", "--timeout", &timeout.to_string()])
        .env("SHADELAB_AUTOGRADER", &dir)
        .env("SHADELAB_GRADER", env!("CARGO_BIN_EXE_shadelab-grade"))
        .env("SHADELAB_ROOT", workspace_root())
        .status()
        .unwrap();
    assert!(status.success(), "{name}: run_autograder exits 0 whatever the submission");
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results/results.json")).unwrap()).unwrap();
    println!("{name}: score {} in {} s", results["score"], results["execution_time"]);
    conforms(&results);
    results
}

fn flat(from: &Path, to: &Path) {
    for lab in ["shadow", "envmap", "normalmap"] {
        for entry in std::fs::read_dir(from.join(lab)).unwrap() {
            let path = entry.unwrap().path();
            std::fs::copy(&path, to.join(path.file_name().unwrap())).unwrap();
        }
    }
}

fn test_output(results: &serde_json::Value, task: &str) -> String {
    let tests = results["tests"].as_array().unwrap();
    tests.iter().filter(|t| t["number"] == task).map(|t| t["output"].as_str().unwrap().to_owned()).collect()
}

#[test]
fn run_autograder_writes_valid_results_for_every_kind_of_submission() {
    let root = workspace_root();
    let base = std::env::temp_dir().join(format!("shadelab-gradescope-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let zip_path = base.join("autograder.zip");
    shadelab_grade::gradescope::kit(&root, &zip_path).unwrap();
    let zip = entries(&std::fs::read(&zip_path).unwrap());
    for name in ["setup.sh", "run_autograder", "shadelab/Cargo.lock", "shadelab/solutions/shadow/shadow.wgsl"] {
        assert!(zip.contains_key(name), "the zip has {name}");
    }
    assert!(zip.keys().all(|k| !k.contains("/target/")), "no build output in the zip");
    let script: PathBuf = base.join("run_autograder");
    std::fs::write(&script, &zip["run_autograder"]).unwrap();

    // Correct, uploaded flat: every test passes, hidden views shown after publishing.
    let correct = run(&script, &base, "correct", |to| flat(&root.join("solutions"), to), 300);
    assert_eq!(correct["score"], 2.0, "{correct}");
    let tests = correct["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 4, "public and hidden views of two tasks: {correct}");
    assert!(tests.iter().all(|t| t["status"] == "passed"));
    assert!(tests.iter().any(|t| t["visibility"] == "after_published"));

    // The handout, in lab folders: nothing passes, and the output says why.
    let wrong = run(&script, &base, "wrong", |to| copy_dir(&root.join("shaders"), to), 300);
    assert_eq!(wrong["score"], 0.0, "{wrong}");
    assert!(test_output(&wrong, "shadow-2.4").contains("placeholder"), "{wrong}");

    // A syntax error in a task's function: the task is an error at the line, the other passes.
    let broken = run(
        &script,
        &base,
        "broken",
        |to| {
            flat(&root.join("solutions"), to);
            // In Task 3.1's own function (a mistake elsewhere in the file would leave the task,
            // judged in the reference, passing).
            let file = to.join("envmap.wgsl");
            let text = std::fs::read_to_string(&file).unwrap();
            let at = text.find("fn camera_ray_world").unwrap();
            let (head, tail) = text.split_at(at);
            std::fs::write(&file, format!("{head}{}", tail.replacen("return", "return +", 1))).unwrap();
        },
        300,
    );
    assert_eq!(broken["score"], 1.0, "{broken}");
    assert!(test_output(&broken, "envmap-3.1").contains("envmap.wgsl:"), "{broken}");

    // One that never finishes within the limit: a loop in Task 2.4's function, run for every
    // fragment, stalls each render for tens of seconds on lavapipe (a GPU runs it in
    // milliseconds, so only lavapipe can show it).
    let adapter = shadelab_render::Gpu::headless().unwrap().summary();
    if adapter.is_llvmpipe() {
        let hanging = run(
            &script,
            &base,
            "hanging",
            |to| {
                flat(&root.join("solutions"), to);
                let file = to.join("shadow.wgsl");
                let text = std::fs::read_to_string(&file).unwrap();
                let at = text.find("fn shadow_coefficient").unwrap();
                let body = at + text[at..].find('{').unwrap() + 1;
                let stall = "\n    var n = 1u;\n    for (var i = 0u; i < 60000u; i++) {\n        n = (n ^ (n >> 13u)) * 747796405u + i;\n        n = (n ^ (n >> 7u)) * 2891336453u;\n    }\n    if n == 7u { return 0.5; }";
                let slow = format!("{}{stall}{}", &text[..body], &text[body..]);
                std::fs::write(&file, slow).unwrap();
            },
            10,
        );
        assert_eq!(hanging["score"], 0.0, "{hanging}");
        assert!(hanging["output"].as_str().unwrap().contains("ran out of time"), "{hanging}");
        assert_eq!(hanging["tests"].as_array().unwrap().len(), 4, "every test, at 0 points: {hanging}");
        assert!(hanging["execution_time"].as_u64().unwrap() < 20);
    } else {
        println!("the hanging submission skipped: it only stalls on lavapipe, not on {adapter}");
    }
    let _ = std::fs::remove_dir_all(&base);
}
