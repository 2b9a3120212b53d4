//! Grading is deterministic: the whole mutation suite, graded three times by fresh graders on
//! fresh devices (no cache between them), gives bit-identical scores in every view.

mod common;

use common::mutation_submission;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::{Gpu, workspace_root};

#[test]
fn three_gradings_of_the_mutation_suite_give_identical_scores() {
    let root = workspace_root();
    let scratch = std::env::temp_dir().join(format!("shadelab-determinism-{}", std::process::id()));
    let mut runs = Vec::new();
    for _ in 0..3 {
        let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
        let mut grader = Grader::new(&gpu, &root).unwrap();
        let mut scores = Vec::new();
        for task in grader.tasks().to_vec() {
            for m in grader.mutations(&task.task.id).to_vec() {
                let dir = mutation_submission(&scratch, &task, &m);
                // The public views, without hints: the renders and metrics are what is tested.
                let options =
                    GradeOptions { hidden: false, only: vec![task.task.id.clone()], out: None, skip_hints: true };
                let report = grader.grade(&Submission::open(&dir).unwrap(), &options);
                for view in &report.tasks[0].views {
                    scores.push((m.name.clone(), view.view.clone(), view.output.clone(), view.isolated.clone()));
                }
            }
        }
        runs.push(scores);
    }
    let _ = std::fs::remove_dir_all(&scratch);
    println!("{} view scores per run", runs[0].len());
    assert!(runs[0].len() > 74, "every mutation is graded in at least one view");
    for (i, run) in runs.iter().enumerate().skip(1) {
        for (a, b) in runs[0].iter().zip(run) {
            assert_eq!(a, b, "run {} differs from run 1", i + 1);
        }
        assert_eq!(run.len(), runs[0].len());
    }
}
