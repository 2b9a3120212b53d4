//! The Gradescope kit as Gradescope runs it: the zip that `shadelab-grade autograder --zip`
//! writes, unpacked into a fresh folder laid out like `/autograder` (`source/` with the zip's
//! contents) and its `setup.sh` run there in a fresh HOME, as Gradescope builds its image;
//! then, in a copy of that folder per upload (a container of the image: `submission/` with the
//! upload, `results/`), its own `run_autograder`, with the mode the zip gives it, run as
//! Gradescope runs it: for a correct upload (flat), a wrong one (in lab folders), a broken one,
//! one that cannot be laid out, one whose grader crashes and one that never finishes; every
//! results.json checked against the specification.
//!
//! What is not Gradescope's: the kit's prebuilt grader is the one these tests were built with
//! (`autograder --prebuilt`), so `setup.sh` installs it rather than building one (which needs
//! the network and minutes), and installs no package where Mesa's are there already; the
//! folder laid out like `/autograder` is another one (`/autograder` is not the test's to
//! write), which the scripts find as their own; and to keep the test short the kit is written
//! for two tasks (`autograder --tasks`).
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

/// The entries of a zip, stored or deflated (what the kit writes), by name, read through the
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
        let method = u16_at(at + 10);
        let (packed, size) = (u32_at(at + 20), u32_at(at + 24));
        let (name_len, extra, comment) = (u16_at(at + 28), u16_at(at + 30), u16_at(at + 32));
        let mode = (u32_at(at + 38) >> 16) as u32;
        let local = u32_at(at + 42);
        let name = String::from_utf8(zip[at + 46..at + 46 + name_len].to_vec()).unwrap();
        assert_eq!(u32_at(local), 0x0403_4b50, "{name}: a local header where the directory says");
        let start = local + 30 + u16_at(local + 26) + u16_at(local + 28);
        let data = &zip[start..start + packed];
        let bytes = match method {
            0 => data.to_vec(),
            8 => miniz_oxide::inflate::decompress_to_vec(data).unwrap(),
            other => panic!("{name}: method {other}"),
        };
        assert_eq!(bytes.len(), size, "{name}: its size");
        out.insert(name, Entry { bytes, mode });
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

/// The grader these tests were built with.
const GRADER: &str = env!("CARGO_BIN_EXE_shadelab-grade");

impl Kit {
    /// The kit for [`TASKS`], grading with a limit of `timeout` seconds, with the grader these
    /// tests were built with as its prebuilt one.
    fn write(dir: &Path, timeout: u64) -> Kit {
        Self::written(dir, &["--timeout", &timeout.to_string(), "--prebuilt", GRADER])
    }

    /// The kit for [`TASKS`] written with `args` too.
    fn written(dir: &Path, args: &[&str]) -> Kit {
        let zip = dir.join("autograder.zip");
        let output = Command::new(GRADER)
            .args(["autograder", "--tasks", TASKS])
            .args(args)
            .arg("--zip")
            .arg(&zip)
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        Kit { entries: entries(&std::fs::read(&zip).unwrap()) }
    }

    /// The image Gradescope builds from the kit: the zip unpacked into `dir/source` (modes
    /// included) and its `setup.sh` run there, as root runs it there, in a fresh HOME.
    fn image(&self, dir: &Path) -> PathBuf {
        let said = self.set_up(dir, |_| {});
        assert!(said.contains("the kit's prebuilt grader runs here"), "{said}");
        dir.to_owned()
    }

    /// Unpacks the kit into `dir/source`, lets `home` prepare the fresh HOME, and runs
    /// `setup.sh`; returns what it printed.
    fn set_up(&self, dir: &Path, home: impl Fn(&Path)) -> String {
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
        let fresh = dir.join("home");
        std::fs::create_dir_all(&fresh).unwrap();
        home(&fresh);
        let setup = Command::new(source.join("setup.sh")).current_dir(&source).env("HOME", &fresh).output().unwrap();
        let said = String::from_utf8_lossy(&setup.stdout).into_owned();
        assert!(setup.status.success(), "setup.sh: {said}{}", String::from_utf8_lossy(&setup.stderr));
        said
    }
}

/// Runs the kit's `run_autograder` on `upload` in a container of `image`: a copy of it laid
/// out like `/autograder`, with `run_autograder` where Gradescope puts it, `upload` in
/// `submission/` and an empty `results/`; run as Gradescope runs it (no arguments, from
/// another folder), with `env` added. Returns the results it wrote, checked against the
/// specification.
fn run(image: &Path, name: &str, upload: impl Fn(&Path), env: &[(&str, &str)]) -> serde_json::Value {
    let dir = image.with_file_name(name);
    // A process of its own copies the image, programs included (see `common::write_program`).
    let copied = Command::new("cp").arg("-a").arg(image).arg(&dir).status().unwrap();
    assert!(copied.success(), "cp -a {} {}", image.display(), dir.display());
    let script = dir.join("run_autograder");
    let kit_script = dir.join("source/run_autograder");
    let mode = std::fs::metadata(&kit_script).unwrap().permissions().mode();
    common::write_program(&script, &std::fs::read(&kit_script).unwrap(), mode & 0o777);
    for folder in ["submission", "results"] {
        std::fs::create_dir_all(dir.join(folder)).unwrap();
    }
    upload(&dir.join("submission"));
    let status = Command::new(&script).current_dir(image.parent().unwrap()).envs(env.iter().copied()).status().unwrap();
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
    let image = kit.image(&base.path().join("image"));
    for log in ["solutions.log", "shaders.log"] {
        let said = std::fs::read_to_string(image.join("source").join(log)).unwrap();
        assert!(said.contains("shadow-2.4") && said.contains("envmap-3.1"), "setup graded the kit's tasks: {said}");
    }
    let run_autograder = String::from_utf8_lossy(&kit.entries["run_autograder"].bytes).into_owned();
    assert!(
        run_autograder.contains(&format!("--timeout 300 --tasks {TASKS}")),
        "the limit and the tasks in the script: {run_autograder}"
    );
    for name in
        ["setup.sh", "run_autograder", "bin/shadelab-grade", "shadelab/Cargo.lock", "shadelab/rust-toolchain.toml"]
    {
        assert!(kit.entries.contains_key(name), "the zip has {name}");
    }
    for name in ["setup.sh", "run_autograder", "bin/shadelab-grade"] {
        assert_eq!(kit.entries[name].mode & 0o111, 0o111, "{name} is executable in the zip");
    }
    assert!(kit.entries.keys().all(|k| !k.contains("/target/")), "no build output in the zip");
    // The zip's checkout is this one, the one its grader was built from, byte for byte.
    let mut checkout = BTreeMap::new();
    for folder in ["crates", "tasks", "solutions", "assets"] {
        files(&root.join(folder), &root, &mut checkout);
    }
    for file in ["Cargo.toml", "Cargo.lock", "rust-toolchain.toml"] {
        checkout.insert(file.into(), std::fs::read(root.join(file)).unwrap());
    }
    for (path, bytes) in &checkout {
        let name = format!("shadelab/{}", path.display());
        assert!(kit.entries.get(&name).is_some_and(|e| &e.bytes == bytes), "{name} is in the zip as in the checkout");
    }

    // Correct, uploaded flat: every test passes, hidden views shown after publishing.
    let correct = run(&image, "correct", |to| flat(&root.join("solutions"), to), &[]);
    assert_eq!(total(&correct), 2.0, "{correct}");
    let tests = correct["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 4, "public and hidden views of two tasks: {correct}");
    assert!(tests.iter().all(|t| t["status"] == "passed"));
    assert!(tests.iter().any(|t| t["visibility"] == "after_published"));
    let graded = base.path().join("correct");
    assert!(graded.join("source/cache").read_dir().is_ok_and(|mut d| d.next().is_some()), "the kit's own cache");

    // The handout, in lab folders: nothing passes, and the output says why.
    let wrong = run(&image, "wrong", |to| copy_dir(&root.join("shaders"), to), &[]);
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
        &image,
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
        &image,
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
    let image = Kit::write(base.path(), 300).image(&base.path().join("image"));
    let crashed = run(&image, "crashed", |to| flat(&root.join("solutions"), to), &[("SHADELAB_GRADE_TEST_ABORT", "1")]);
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
    let image = Kit::write(base.path(), timeout).image(&base.path().join("image"));
    let hanging = run(
        &image,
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

/// A kit without a prebuilt grader: `setup.sh` builds one from the zip's checkout with the
/// toolchain it pins and its `Cargo.lock`, through rustup's cargo in HOME (here a stand-in
/// that notes how it was called and "builds" by copying this grader), installs it where
/// `run_autograder` runs it, and renders the reference with it.
fn a_kit_without_a_prebuilt_grader() -> Result<(), Failed> {
    let base = common::scratch("gradescope-build");
    let kit = Kit::written(base.path(), &[]);
    assert!(!kit.entries.contains_key("bin/shadelab-grade"));
    let noted = base.path().join("cargo.txt");
    let said = kit.set_up(&base.path().join("image"), |home| {
        let bin = home.join(".cargo/bin");
        std::fs::create_dir_all(&bin).unwrap();
        common::write_program(&bin.join("rustup"), b"#!/bin/sh\nexit 0\n", 0o755);
        let cargo = format!(
            "#!/bin/sh\necho \"$RUSTUP_TOOLCHAIN $* in $(pwd)\" > '{}'\nmkdir -p target/release\ncp '{GRADER}' target/release/shadelab-grade\n",
            noted.display()
        );
        common::write_program(&bin.join("cargo"), cargo.as_bytes(), 0o755);
    });
    assert!(said.contains("the kit has no prebuilt grader: building one"), "{said}");
    let toolchain = std::fs::read_to_string(workspace_root().join("rust-toolchain.toml")).unwrap();
    let pinned = toolchain.lines().find_map(|l| l.strip_prefix("channel = \"")?.strip_suffix('"')).unwrap();
    let call = std::fs::read_to_string(&noted).unwrap();
    let checkout = base.path().join("image/source/shadelab");
    assert_eq!(call.trim(), format!("{pinned} build --release --locked -p shadelab-grade in {}", checkout.display()));
    let source = base.path().join("image/source");
    assert!(std::fs::metadata(source.join("bin/shadelab-grade")).unwrap().permissions().mode() & 0o111 != 0);
    let said = std::fs::read_to_string(source.join("solutions.log")).unwrap();
    assert!(said.contains("2 of 2 tasks passed"), "the built grader rendered the reference: {said}");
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
        Trial::test(
            "without_a_prebuilt_grader_setup_builds_one_with_the_pinned_toolchain",
            a_kit_without_a_prebuilt_grader,
        ),
        Trial::test("an_upload_that_never_finishes_gets_every_test_at_0_with_the_reason", a_hang)
            .with_ignored_flag(!stalls),
    ];
    libtest_mimic::run(&args, trials).exit_code()
}
