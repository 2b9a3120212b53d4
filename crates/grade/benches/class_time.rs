//! A class through `shadelab-grade --batch --jobs 2`, as an instructor runs it: a generated
//! class of `SHADELAB_CLASS` submissions (default 24; 100 for the full class), half of them
//! correct, a third with one task's function replaced by one of the suite's known mistakes (in
//! turn), some that do not compile, and one that stalls past the time limit (20 s). Graded
//! twice: with no reference renders cached (the first run) and with them cached on disk (every
//! later run, or after `shadelab-grade solutions --cache`). Prints the wall time, the cost per
//! submission besides the stalling one, what a class of 100 (one of which stalls) takes at
//! that rate, and what the class at a glance (statistics, similar code) costs of the batch.
//!
//! `cargo bench -p shadelab-grade --bench class_time`.

use shadelab_grade::batch::{Scoring, StudentResult};
use shadelab_grade::class::Class;
use shadelab_grade::manifest::load_tasks;
use shadelab_grade::mutation::{self, Expect};
use shadelab_render::shader::splice;
use shadelab_render::workspace_root;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// The lab files of a submission laid out like `shaders/`.
fn copy_lab_files(from: &Path, to: &Path) {
    for lab in ["shadow", "envmap", "normalmap"] {
        std::fs::create_dir_all(to.join(lab)).unwrap();
        for entry in std::fs::read_dir(from.join(lab)).unwrap() {
            let path = entry.unwrap().path();
            std::fs::copy(&path, to.join(lab).join(path.file_name().unwrap())).unwrap();
        }
    }
}

fn main() {
    let root = workspace_root();
    let size: usize = std::env::var("SHADELAB_CLASS").ok().and_then(|n| n.parse().ok()).unwrap_or(24);
    let tasks = load_tasks(&root.join("tasks")).unwrap();
    // Every known mistake as (lab folder, file, the file with the mistake spliced in).
    let mut mistakes = Vec::new();
    for t in &tasks {
        let lab = t.lab().name();
        let file = root.join("solutions").join(lab).join(&t.task.file);
        let reference = std::fs::read_to_string(&file).unwrap();
        let functions: Vec<&str> = t.task.functions.iter().map(String::as_str).collect();
        for m in mutation::load(&root.join("tasks"), &t.task.id).unwrap() {
            if let Expect::Wrong { .. } = m.expect
                && let Ok(text) = splice(&reference, &m.text, &functions)
            {
                mistakes.push((lab, t.task.file.clone(), text));
            }
        }
    }

    let base = std::env::temp_dir().join(format!("shadelab-bench-class-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let class = base.join("class");
    let mut kinds = [0usize; 4];
    for i in 0..size {
        let dir = class.join(format!("student-{i:03}"));
        copy_lab_files(&root.join("solutions"), &dir);
        let kind = if i == 1 { 3 } else { [0, 1, 0, 1, 0, 2][i % 6] };
        kinds[kind] += 1;
        match kind {
            1 => {
                let (lab, file, text) = &mistakes[(i * 7) % mistakes.len()];
                std::fs::write(dir.join(lab).join(file), text).unwrap();
            }
            2 => {
                let file = dir.join("envmap/envmap.wgsl");
                let text = std::fs::read_to_string(&file).unwrap().replacen("\n    return ", "\n    return = ", 1);
                std::fs::write(file, text).unwrap();
            }
            3 => {
                // A loop that keeps lavapipe busy for seconds per frame.
                let file = dir.join("shadow/shadow.wgsl");
                let text = std::fs::read_to_string(&file).unwrap();
                let at = text.find("fn shadow_coefficient").unwrap();
                let body = at + text[at..].find('{').unwrap() + 1;
                let stall = "\n    var n = 1u;\n    for (var i = 0u; i < 60000u; i++) {\n        n = (n ^ (n >> 13u)) * 747796405u + i;\n    }\n    if n == 7u { return 0.5; }";
                std::fs::write(&file, format!("{}{stall}{}", &text[..body], &text[body..])).unwrap();
            }
            _ => {}
        }
    }
    println!(
        "a class of {size}: {} correct, {} with one known mistake, {} that do not compile, {} that stalls (2 jobs, --timeout 20)",
        kinds[0], kinds[1], kinds[2], kinds[3]
    );
    let out = base.join("out");
    for run in ["no reference renders cached", "reference renders cached"] {
        let started = Instant::now();
        let status = Command::new(env!("CARGO_BIN_EXE_shadelab-grade"))
            .args([
                "--batch",
                class.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--jobs",
                "2",
                "--timeout",
                "20",
            ])
            .stdout(if std::env::var_os("SHADELAB_VERBOSE").is_some() {
                std::process::Stdio::inherit()
            } else {
                std::process::Stdio::null()
            })
            .status()
            .unwrap();
        let seconds = started.elapsed().as_secs_f64();
        // A class has one stalling submission whatever its size: it holds one of the two jobs
        // for the time limit, about half of that in wall time, which does not grow with it.
        let stalling = usize::from(size > 1);
        let stall = 20.0 / 2.0 * stalling as f64;
        let per_submission = (seconds - stall).max(0.0) / (size - stalling).max(1) as f64;
        println!(
            "  {run}: {seconds:.1} s, {per_submission:.2} s per submission besides the stalling one, \
             a class of 100 in {:.1} min (exit {:?})",
            (per_submission * 99.0 + stall) / 60.0,
            status.code()
        );
        // What the class at a glance costs within that: made again from the students' results,
        // as the batch makes it from the results it holds.
        let read = |path: std::path::PathBuf| std::fs::read_to_string(path).unwrap();
        let scoring: Vec<Scoring> = serde_json::from_str(&read(out.join("scoring.json"))).unwrap();
        let results: Vec<StudentResult> = std::fs::read_dir(&out)
            .unwrap()
            .flatten()
            .filter(|e| e.path().join("student.json").is_file())
            .map(|e| serde_json::from_str(&read(e.path().join("student.json"))).unwrap())
            .collect();
        let started = Instant::now();
        let statistics = Class::of(&results, &scoring);
        let written = [
            statistics.page(),
            statistics.tasks_csv(),
            statistics.mistakes_csv(),
            serde_json::to_string_pretty(&statistics).unwrap(),
        ];
        let cost = started.elapsed().as_secs_f64();
        println!(
            "    the class at a glance: {:.0} ms of it ({:.2}% of the batch; {} KB written, {} groups of similar code)",
            cost * 1000.0,
            100.0 * cost / seconds,
            written.iter().map(String::len).sum::<usize>() / 1000,
            statistics.similar.len()
        );
    }
    let _ = std::fs::remove_dir_all(&base);
}
