//! The Gradescope kit as Gradescope runs it: the zip that `shadelab-grade autograder --zip`
//! writes, unpacked into a fresh folder laid out like `/autograder` (`source/` with the zip's
//! contents, `submission/` with the upload, `results/`), and its own `run_autograder`, with
//! the mode the zip gives it, run from there on the zip's own checkout (tasks, reference,
//! assets): for a correct upload (flat), a wrong one (in lab folders), a broken one, one whose
//! grader crashes and one that never finishes; every results.json checked against the
//! specification.
//!
//! Two things are not Gradescope's. `setup.sh` is not run: it installs packages and builds the
//! grader from the zip's checkout with cargo (minutes), so the grader on `PATH`, where
//! `setup.sh` installs it, is cargo's build of this checkout, whose sources the test finds
//! byte for byte in the zip. And the folder laid out like `/autograder` is another one
//! (`/autograder` is not the test's to write), which `run_autograder` finds as its own; to
//! keep the test short the kit is written for two tasks (`autograder --tasks`).
//!
//! The upload that never finishes stalls only on lavapipe: on another adapter the harness
//! reports that test as ignored, with the reason.

mod common;

use common::{conforms, copy_dir};
use libtest_mimic::{Arguments, Failed, Trial};
use shadelab_grade::batch::total;
use shadelab_render::workspace_root;
use std::collections::BTreeMap;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One entry of a zip: its bytes and the Unix mode its central directory gives it.
struct Entry {
    bytes: Vec<u8>,
    mode: u32,
}

/// The entries of a zip with stored entries (what the kit writes), by name, read through the
/// central directory as an unzip tool reads them.
fn entries(zip: &[u8]) -> BTreeMap<String, Entry> {
    let u16_at = |i: usize| u16::from_le_bytes([zip[i], zip[i + 1]]) as usize;
    let u32_at = |i: usize| u32::from_le_bytes(zip[i..i + 4].try_into().unwrap()) as usize;
    let end = (0..=zip.len() - 22).rev().find(|&i| u32_at(i) == 0x0605_4b50).expect("an end of central directory");
    let (count, mut at) = (u16_at(end + 10), u32_at(end + 16));
    let mut out = BTreeMap::new();
    for _ in 0..count {
        assert_eq!(u32_at(at), 0x0201_4b50, "a central directory entry");
        assert_eq!(zip[at + 5], 3, "made by Unix, so that the mode counts");
        assert_eq!(u16_at(at + 10), 0, "stored");
        let (size, name_len, extra, comment) = (u32_at(at + 20), u16_at(at + 28), u16_at(at + 30), u16_at(at + 32));
        let mode = (u32_at(at + 38) >> 16) as u32;
        let local = u32_at(at + 42);
        let name = String::from_utf8(zip[at + 46..at + 46 + name_len].to_vec()).unwrap();
        assert_eq!(u32_at(local), 0x0403_4b50, "{name}: a local header where the directory says");
        let start = local + 30 + u16_at(local + 26) + u16_at(local + 28);
        out.insert(name, Entry { bytes: zip[start..start + size].to_vec(), mode });
        at += 46 + name_len + extra + comment;
    }
    out
}

/// The kit, as the command writes it.
struct Kit {
    entries: BTreeMap<String, Entry>,
}

/// The tasks the kits are written for.
const TASKS: &str = "shadow-2.4,envmap-3.1";

impl Kit {
    /// The kit for [`TASKS`], grading with a limit of `timeout` seconds.
    fn write(dir: &Path, timeout: u64) -> Kit {
        let zip = dir.join("autograder.zip");
        let output = Command::new(env!("CARGO_BIN_EXE_shadelab-grade"))
            .args(["autograder", "--tasks", TASKS, "--timeout", &timeout.to_string(), "--zip"])
            .arg(&zip)
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        Kit { entries: entries(&std::fs::read(&zip).unwrap()) }
    }

    /// A fresh folder laid out like `/autograder`, with the zip unpacked into `source/`
    /// (modes included) and `run_autograder` where Gradescope puts it, `upload` in
    /// `submission/` and an empty `results/`.
    fn autograder(&self, dir: &Path, upload: impl Fn(&Path)) -> PathBuf {
        let source = dir.join("source");
        for (name, entry) in &self.entries {
            let path = source.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            if entry.mode & 0o111 == 0 {
                std::fs::write(&path, &entry.bytes).unwrap();
                std::fs::set_permissions(&path, std::fs::Permissions::from_mode(entry.mode & 0o777)).unwrap();
            } else {
                common::write_program(&path, &entry.bytes, entry.mode & 0o777);
            }
        }
        let script = dir.join("run_autograder");
        common::write_program(
            &script,
            &self.entries["run_autograder"].bytes,
            self.entries["run_autograder"].mode & 0o777,
        );
        for folder in ["submission", "results"] {
            std::fs::create_dir_all(dir.join(folder)).unwrap();
        }
        upload(&dir.join("submission"));
        script
    }
}

/// The folder holding the grader as `setup.sh` installs it, `shadelab-grade`.
fn grader_on_path(dir: &Path) -> PathBuf {
    let bin = dir.join("bin");
    if !bin.exists() {
        std::fs::create_dir_all(&bin).unwrap();
        std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_shadelab-grade"), bin.join("shadelab-grade")).unwrap();
    }
    bin
}

/// Runs the kit's `run_autograder` on `upload` in a fresh folder laid out like /autograder,
/// as Gradescope does (no arguments, from another folder), with `env` added; returns the
/// results it wrote, checked against the specification.
fn run(kit: &Kit, base: &Path, name: &str, upload: impl Fn(&Path), env: &[(&str, &str)]) -> serde_json::Value {
    let dir = base.join(name);
    let script = kit.autograder(&dir, upload);
    let path = format!("{}:{}", grader_on_path(base).display(), std::env::var("PATH").unwrap_or_default());
    let status = Command::new(&script).current_dir(base).env("PATH", path).envs(env.iter().copied()).status().unwrap();
    assert!(status.success(), "{name}: run_autograder exits 0 whatever the submission");
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results/results.json")).unwrap()).unwrap();
    println!("{name}: score {} in {} s", total(&results), results["execution_time"]);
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
    tests.iter().filter(|t| t["extra_data"]["task"] == task).map(|t| t["output"].as_str().unwrap().to_owned()).collect()
}

/// Every file under `dir`, by its path from `dir`.
fn files(dir: &Path, under: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "target") {
                files(&path, under, out);
            }
        } else {
            out.insert(path.strip_prefix(under).unwrap().to_owned(), std::fs::read(&path).unwrap());
        }
    }
}

/// The zip's layout and modes, and the kit's `run_autograder` on the zip's checkout: a
/// correct upload gets every point, the handout none with the reason, a syntax error in one
/// task's function that task's error at its line and the other task's points.
fn every_kind_of_upload() -> Result<(), Failed> {
    let root = workspace_root();
    let base = common::scratch("gradescope");
    let kit = Kit::write(base.path(), 300);
    let run_autograder = String::from_utf8_lossy(&kit.entries["run_autograder"].bytes).into_owned();
    assert!(
        run_autograder.contains(&format!("--timeout 300 --tasks {TASKS}")),
        "the limit and the tasks in the script: {run_autograder}"
    );
    for name in ["setup.sh", "run_autograder", "shadelab/Cargo.lock", "shadelab/solutions/shadow/shadow.wgsl"] {
        assert!(kit.entries.contains_key(name), "the zip has {name}");
    }
    for name in ["setup.sh", "run_autograder"] {
        assert_eq!(kit.entries[name].mode & 0o111, 0o111, "{name} is executable in the zip");
    }
    assert!(kit.entries.keys().all(|k| !k.contains("/target/")), "no build output in the zip");
    // The zip's checkout is this one, the one the grader on PATH was built from, byte for byte.
    let mut checkout = BTreeMap::new();
    for folder in ["crates", "tasks", "solutions", "assets"] {
        files(&root.join(folder), &root, &mut checkout);
    }
    for file in ["Cargo.toml", "Cargo.lock"] {
        checkout.insert(file.into(), std::fs::read(root.join(file)).unwrap());
    }
    for (path, bytes) in &checkout {
        let name = format!("shadelab/{}", path.display());
        assert!(kit.entries.get(&name).is_some_and(|e| &e.bytes == bytes), "{name} is in the zip as in the checkout");
    }

    // Correct, uploaded flat: every test passes, hidden views shown after publishing.
    let correct = run(&kit, base.path(), "correct", |to| flat(&root.join("solutions"), to), &[]);
    assert_eq!(total(&correct), 2.0, "{correct}");
    let tests = correct["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 4, "public and hidden views of two tasks: {correct}");
    assert!(tests.iter().all(|t| t["status"] == "passed"));
    assert!(tests.iter().any(|t| t["visibility"] == "after_published"));
    let graded = base.path().join("correct");
    assert!(graded.join("source/cache").read_dir().is_ok_and(|mut d| d.next().is_some()), "the kit's own cache");

    // The handout, in lab folders: nothing passes, and the output says why.
    let wrong = run(&kit, base.path(), "wrong", |to| copy_dir(&root.join("shaders"), to), &[]);
    assert_eq!(total(&wrong), 0.0, "{wrong}");
    assert!(test_output(&wrong, "shadow-2.4").contains("placeholder"), "{wrong}");

    // A syntax error in a task's function: the task is an error at the line, the other passes.
    // In Task 3.1's own function (a mistake elsewhere in the file would leave the task, judged
    // in the reference, passing).
    let text = std::fs::read_to_string(root.join("solutions/envmap/envmap.wgsl")).unwrap();
    let at = text.find("fn camera_ray_world").unwrap();
    let (head, tail) = text.split_at(at);
    let broken_text = format!("{head}{}", tail.replacen("return", "return +", 1));
    let line = 1 + broken_text[..at + tail.find("return").unwrap()].matches('\n').count();
    assert!(broken_text.lines().nth(line - 1).unwrap().contains("return +"));
    let broken = run(
        &kit,
        base.path(),
        "broken",
        |to| {
            flat(&root.join("solutions"), to);
            std::fs::write(to.join("envmap.wgsl"), &broken_text).unwrap();
        },
        &[],
    );
    assert_eq!(total(&broken), 1.0, "{broken}");
    let output = test_output(&broken, "envmap-3.1");
    assert!(output.contains(&format!("envmap.wgsl:{line}:")), "the error at line {line}: {broken}");

    // An upload that cannot be laid out (here the folder it is copied into cannot be made):
    // results all the same, every test at 0 with why.
    let unplaced = run(
        &kit,
        base.path(),
        "unplaced",
        |to| {
            flat(&root.join("solutions"), to);
            std::fs::write(to.parent().unwrap().join("work"), "a file where the grader's folder goes").unwrap();
        },
        &[],
    );
    assert_eq!(total(&unplaced), 0.0, "{unplaced}");
    assert_eq!(unplaced["tests"].as_array().unwrap().len(), 4, "every test: {unplaced}");
    assert!(unplaced["output"].as_str().unwrap().contains("could not be laid out"), "{unplaced}");
    Ok(())
}

/// A grader that crashes while it grades (its child aborts, as a driver's failed assertion
/// does) still leaves results: every test at 0, and the reason, which names the signal.
fn a_crash() -> Result<(), Failed> {
    let root = workspace_root();
    let base = common::scratch("gradescope-crash");
    let kit = Kit::write(base.path(), 300);
    let crashed = run(
        &kit,
        base.path(),
        "crashed",
        |to| flat(&root.join("solutions"), to),
        &[("SHADELAB_GRADE_TEST_ABORT", "1")],
    );
    assert_eq!(total(&crashed), 0.0, "{crashed}");
    let tests = crashed["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 4, "every test, at 0 points: {crashed}");
    let output = crashed["output"].as_str().unwrap();
    assert!(output.contains("grading failed") && output.contains("SIGABRT"), "{crashed}");
    assert!(tests.iter().all(|t| t["output"].as_str().unwrap().contains("SIGABRT")), "{crashed}");
    Ok(())
}

/// An upload that never finishes within the limit: a loop in Task 2.4's function, run for
/// every fragment, stalls each render for tens of seconds on lavapipe (a GPU runs it in
/// milliseconds, so only lavapipe can show it). Every test at 0 with the reason, once the
/// limit has passed and not long after.
fn a_hang() -> Result<(), Failed> {
    let root = workspace_root();
    let base = common::scratch("gradescope-hang");
    let timeout = 10;
    let kit = Kit::write(base.path(), timeout);
    let hanging = run(
        &kit,
        base.path(),
        "hanging",
        |to| {
            flat(&root.join("solutions"), to);
            let file = to.join("shadow.wgsl");
            let text = std::fs::read_to_string(&file).unwrap();
            let at = text.find("fn shadow_coefficient").unwrap();
            let body = at + text[at..].find('{').unwrap() + 1;
            let stall = "\n    var n = 1u;\n    for (var i = 0u; i < 60000u; i++) {\n        n = (n ^ (n >> 13u)) * 747796405u + i;\n        n = (n ^ (n >> 7u)) * 2891336453u;\n    }\n    if n == 7u { return 0.5; }";
            std::fs::write(&file, format!("{}{stall}{}", &text[..body], &text[body..])).unwrap();
        },
        &[],
    );
    assert_eq!(total(&hanging), 0.0, "{hanging}");
    assert!(hanging["output"].as_str().unwrap().contains("ran out of time"), "{hanging}");
    assert_eq!(hanging["tests"].as_array().unwrap().len(), 4, "every test, at 0 points: {hanging}");
    let seconds = hanging["execution_time"].as_u64().unwrap();
    assert!((timeout..2 * timeout).contains(&seconds), "{seconds} s for a limit of {timeout} s");
    Ok(())
}

fn main() -> std::process::ExitCode {
    let args = Arguments::from_args();
    let adapter =
        shadelab_render::Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)").summary();
    let stalls = adapter.is_llvmpipe();
    if !stalls {
        eprintln!(
            "an_upload_that_never_finishes_gets_every_test_at_0_with_the_reason: ignored: its shader stalls only on lavapipe, not on {adapter}"
        );
    }
    let trials = vec![
        Trial::test("run_autograder_from_the_zip_grades_every_kind_of_upload", every_kind_of_upload),
        Trial::test("a_grader_that_crashes_still_writes_results_with_the_reason", a_crash),
        Trial::test("an_upload_that_never_finishes_gets_every_test_at_0_with_the_reason", a_hang)
            .with_ignored_flag(!stalls),
    ];
    libtest_mimic::run(&args, trials).exit_code()
}
