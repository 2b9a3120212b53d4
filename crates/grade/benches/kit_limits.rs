//! What one upload costs the Gradescope kit, beside Gradescope's smallest container: the time
//! and the peak memory (resident, of the largest process) of grading a correct, a failing and
//! a hanging upload as `run_autograder` does, on every core of this machine and on one
//! (`taskset -c 0`; Gradescope gives half a CPU by default, so its times are about twice
//! these), after the reference's renders were made as `setup.sh` makes them.
//!
//! `cargo bench -p shadelab-grade --bench kit_limits` (add `-- --hang S` to give the hanging
//! upload a limit of S seconds rather than the kit's own, which is long to wait for twice).

use shadelab_grade::gradescope::{PLATFORM_LIMITS, TIMEOUT};
use shadelab_render::workspace_root;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// How long `command` took, its exit status and the peak resident memory of the largest
/// process it ran (its own or a child's it waited for), in MB.
#[expect(clippy::zombie_processes, reason = "wait4 reaps the child, with its resource usage")]
fn measured(command: &mut Command) -> (f64, i32, f64) {
    let started = Instant::now();
    let child = command.spawn().expect("the grader starts");
    let (mut status, mut usage) = (0, unsafe { std::mem::zeroed::<libc::rusage>() });
    // SAFETY: waits for the child just spawned, into locals that outlive the call.
    let waited = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    assert_eq!(waited, child.id() as libc::pid_t, "wait4: {}", std::io::Error::last_os_error());
    (started.elapsed().as_secs_f64(), status, usage.ru_maxrss as f64 / 1024.0)
}

fn grader(cpus: Option<&str>) -> Command {
    let exe = env!("CARGO_BIN_EXE_shadelab-grade");
    match cpus {
        Some(cpus) => {
            let mut command = Command::new("taskset");
            command.args(["-c", cpus, exe]);
            command
        }
        None => Command::new(exe),
    }
}

fn copy_lab_folders(from: &Path, to: &Path) {
    for entry in std::fs::read_dir(from).unwrap().flatten() {
        let target = to.join(entry.file_name());
        std::fs::create_dir_all(&target).unwrap();
        for file in std::fs::read_dir(entry.path()).unwrap().flatten() {
            std::fs::copy(file.path(), target.join(file.file_name())).unwrap();
        }
    }
}

/// The reference with a loop in Task 2.4's function that runs for every fragment: tens of
/// seconds a render on lavapipe, so that grading does not end within any sensible limit.
fn hanging(root: &Path, to: &Path) {
    copy_lab_folders(&root.join("solutions"), to);
    let file = to.join("shadow/shadow.wgsl");
    let text = std::fs::read_to_string(&file).unwrap();
    let at = text.find("fn shadow_coefficient").unwrap();
    let body = at + text[at..].find('{').unwrap() + 1;
    let stall = "\n    var n = 1u;\n    for (var i = 0u; i < 60000u; i++) {\n        n = (n ^ (n >> 13u)) * 747796405u + i;\n    }\n    if n == 7u { return 0.5; }";
    std::fs::write(&file, format!("{}{stall}{}", &text[..body], &text[body..])).unwrap();
}

/// An upload: its name, what lays it out in a folder, the grading's limit in seconds.
type Upload<'a> = (&'a str, Box<dyn Fn(&Path) + 'a>, u64);

fn main() {
    let root = workspace_root();
    let args: Vec<String> = std::env::args().collect();
    let hang_limit = args
        .iter()
        .position(|a| a == "--hang")
        .and_then(|i| args.get(i + 1))
        .map_or(TIMEOUT.as_secs(), |s| s.parse().expect("--hang takes seconds"));
    let scratch = tempfile::tempdir().unwrap();
    let cache = scratch.path().join("cache");
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());

    // setup.sh's last steps: the reference's renders and the known mistakes' into the cache.
    let mut setup = 0.0;
    for shaders in ["solutions", "shaders"] {
        let (seconds, _, _) = measured(
            grader(None)
                .arg("--root")
                .arg(&root)
                .arg("--cache")
                .arg(&cache)
                .arg(root.join(shaders))
                .stdout(std::process::Stdio::null()),
        );
        setup += seconds;
    }
    println!("setup.sh's renders into the cache: {setup:.1} s on {cpus} cores");
    println!("made for {PLATFORM_LIMITS}; the kit stops grading after {} s\n", TIMEOUT.as_secs());

    let uploads: [Upload; 3] = [
        ("correct (the reference)", Box::new(|to| copy_lab_folders(&root.join("solutions"), to)), TIMEOUT.as_secs()),
        ("failing (the handout)", Box::new(|to| copy_lab_folders(&root.join("shaders"), to)), TIMEOUT.as_secs()),
        ("hanging", Box::new(|to| hanging(&root, to)), hang_limit),
    ];
    println!("{:<26} {:>6} {:>8} {:>9} {:>12}", "upload", "CPUs", "limit s", "time s", "peak MB");
    for (name, upload, limit) in &uploads {
        for (label, pinned) in [(cpus.to_string(), None), ("1".to_owned(), Some("0"))] {
            let dir = scratch.path().join("autograder");
            let _ = std::fs::remove_dir_all(&dir);
            for folder in ["submission", "results"] {
                std::fs::create_dir_all(dir.join(folder)).unwrap();
            }
            upload(&dir.join("submission"));
            let (seconds, status, peak) = measured(
                grader(pinned)
                    .args(["gradescope", "--autograder"])
                    .arg(&dir)
                    .arg("--root")
                    .arg(&root)
                    .arg("--cache")
                    .arg(&cache)
                    .args(["--timeout", &limit.to_string()])
                    .stdout(std::process::Stdio::null()),
            );
            assert_eq!(status, 0, "{name}: the autograder exits 0 whatever the upload");
            assert!(dir.join("results/results.json").is_file(), "{name}: results.json written");
            println!("{name:<26} {label:>6} {limit:>8} {seconds:>9.1} {peak:>12.0}");
        }
    }
}
