//! How long grading takes: one submission with the reference renders made from scratch and
//! with them cached, the workbench's check of a lab after a save, and a batch of submissions
//! per minute through the command.
//!
//! `cargo bench -p shadelab-grade --bench grade_time`.

use shadelab_grade::mutation::Expect;
use shadelab_grade::reference::Reference;
use shadelab_grade::{GradeOptions, Grader, Submission, check};
use shadelab_render::shader::NamedText;
use shadelab_render::{Gpu, Lab, workspace_root};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// A correct submission written otherwise than the reference, so that none of its renders is
/// the reference's or one kept from an earlier submission: every task's first valid
/// alternative from the suite, put into the reference together.
fn rewritten(root: &Path, grader: &Grader, out: &Path) -> PathBuf {
    let reference = Reference::open(root).unwrap();
    for &lab in Lab::ALL {
        let mut set = reference.lab(lab).unwrap();
        for task in grader.tasks().iter().filter(|t| t.lab() == lab) {
            let valid = grader.mutations(&task.task.id).iter().find(|m| matches!(m.expect, Expect::Valid { .. }));
            if let Some(valid) = valid {
                let file = [NamedText { name: &task.task.file, text: &valid.text }];
                set = check::splice(&set, lab, task, &file, None).unwrap();
            }
        }
        std::fs::create_dir_all(out.join(lab.name())).unwrap();
        for name in lab.files() {
            std::fs::write(out.join(lab.name()).join(name), &set.get(name).unwrap().text).unwrap();
        }
    }
    out.to_owned()
}

fn main() {
    let root = workspace_root();
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    println!("adapter: {}", gpu.summary());
    let options = GradeOptions { hidden: true, ..Default::default() };
    let mut grader = Grader::new(&gpu, &root).unwrap();
    let views: usize = grader
        .tasks()
        .iter()
        .map(|t| (t.task.views.public.len() + t.task.views.hidden.len()) * t.task.outputs.len())
        .sum();
    println!("{} tasks, {views} comparisons per submission (all views)", grader.tasks().len());

    let t = Instant::now();
    let report = grader.grade(&Submission::open(&root.join("solutions")).unwrap(), &options);
    println!(
        "one submission, references rendered too: {:.2} s ({} tasks passed)",
        t.elapsed().as_secs_f64(),
        report.tasks.iter().filter(|t| t.passed).count()
    );
    let base = std::env::temp_dir().join(format!("shadelab-bench-class-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let correct = rewritten(&root, &grader, &base.join("rewritten"));
    let t = Instant::now();
    let report = grader.grade(&Submission::open(&correct).unwrap(), &options);
    println!(
        "one correct submission (each task's first valid alternative), references cached: {:.2} s ({} tasks passed)",
        t.elapsed().as_secs_f64(),
        report.tasks.iter().filter(|t| t.passed).count()
    );
    let t = Instant::now();
    grader.grade(&Submission::open(&correct).unwrap(), &options);
    println!("the same submission again, its renders kept: {:.2} s", t.elapsed().as_secs_f64());

    // The workbench's live status after a save: the lab's tasks on their public views, where
    // the save changed one task's function (Task 2.5's, the same result in other words).
    let live = GradeOptions {
        hidden: false,
        only: lab_tasks(&grader, "shadow"),
        skip_hints: true,
        skip_combined: true,
        out: None,
    };
    let edited = base.join("edited");
    for (i, text) in
        [None, Some("// the student's words\n    return ambient + shadow_coeff * (diffuse + specular) + emission;")]
            .iter()
            .enumerate()
    {
        copy_lab(&correct, &edited, "shadow");
        if let Some(text) = text {
            let file = edited.join("shadow/shadow.wgsl");
            let original = std::fs::read_to_string(&file).unwrap();
            let at = original.find("fn shade(").unwrap();
            let body = at + original[at..].find('{').unwrap() + 1;
            let end = body + original[body..].find('}').unwrap();
            std::fs::write(&file, format!("{}\n    {text}\n{}", &original[..body], &original[end..])).unwrap();
        }
        let t = Instant::now();
        let report = grader.grade(&Submission::open(&edited).unwrap(), &live);
        println!(
            "the shadow lab's live status{}: {:.2} s ({} of {} tasks passed)",
            if i == 0 { " (its renders kept from above)" } else { " after a save that changed Task 2.5's function" },
            t.elapsed().as_secs_f64(),
            report.tasks.iter().filter(|t| t.passed).count(),
            report.tasks.len()
        );
    }
    let t = Instant::now();
    grader.grade(&Submission::open(&root.join("shaders")).unwrap(), &options);
    println!(
        "one failing submission (the handout; hints rendered too), references cached: {:.2} s",
        t.elapsed().as_secs_f64()
    );
    let t = Instant::now();
    grader.grade(&Submission::open(&root.join("shaders")).unwrap(), &options);
    println!("the same failing submission again, hints cached too: {:.2} s", t.elapsed().as_secs_f64());

    // A class of 8 through the command: 4 correct, 4 handouts.
    std::fs::create_dir_all(base.join("class")).unwrap();
    for i in 0..8 {
        let from = root.join(if i % 2 == 0 { "solutions" } else { "shaders" });
        Command::new("cp").arg("-r").arg(&from).arg(base.join("class").join(format!("student-{i}"))).status().unwrap();
    }
    let t = Instant::now();
    let status = Command::new(env!("CARGO_BIN_EXE_shadelab-grade"))
        .args(["--batch", base.join("class").to_str().unwrap(), "--out", base.join("out").to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    let seconds = t.elapsed().as_secs_f64();
    println!(
        "batch of 8 (4 correct, 4 handouts), {} jobs: {seconds:.1} s, {:.1} submissions per minute (exit {:?})",
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        8.0 * 60.0 / seconds,
        status.code()
    );
    let _ = std::fs::remove_dir_all(&base);
}

fn lab_tasks(grader: &Grader, lab: &str) -> Vec<String> {
    grader.tasks().iter().filter(|t| t.lab().name() == lab).map(|t| t.task.id.clone()).collect()
}

/// `from`'s files of `lab` into `to`, replacing what was there.
fn copy_lab(from: &Path, to: &Path, lab: &str) {
    std::fs::create_dir_all(to.join(lab)).unwrap();
    for entry in std::fs::read_dir(from.join(lab)).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, to.join(lab).join(path.file_name().unwrap())).unwrap();
    }
}
