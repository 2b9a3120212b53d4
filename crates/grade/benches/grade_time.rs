//! How long grading takes: one submission with the reference renders made from scratch and
//! with them cached, and a batch of submissions per minute through the command.
//!
//! `cargo bench -p shadelab-grade --bench grade_time`.

use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::{Gpu, workspace_root};
use std::process::Command;
use std::time::Instant;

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
    let t = Instant::now();
    grader.grade(&Submission::open(&root.join("solutions")).unwrap(), &options);
    println!("one correct submission, references cached: {:.2} s", t.elapsed().as_secs_f64());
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
    let base = std::env::temp_dir().join(format!("shadelab-bench-class-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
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
