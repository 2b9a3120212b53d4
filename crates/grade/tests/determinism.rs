//! Grading is deterministic: submissions graded three times by fresh graders on fresh devices
//! (no cache between them) give bit-identical scores in every view.
//!
//! The test grades a fixed-seed sample that covers every task and, through their views, every
//! pass and output (the shadow map, the lit pass and its shadow-term view, the depth-map view,
//! the environment pass and its direction view, cube maps with and without mipmaps): per task
//! the reference and two seeded mutations, in all views. The seed is printed and
//! SHADELAB_DETERMINISM_SEED overrides it. The whole mutation suite is the ignored test:
//! `cargo test --release -p shadelab-grade --test determinism -- --ignored`.

mod common;

use common::mutation_submission;
use shadelab_grade::manifest::LoadedTask;
use shadelab_grade::metric::Scores;
use shadelab_grade::mutation::Mutation;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::{Gpu, workspace_root};
use std::path::PathBuf;

/// (task, mutation or "reference", view, output, scores) for every view of every submission.
type Run = Vec<(String, String, String, String, Scores)>;

fn grade_three_times(pick: impl Fn(&LoadedTask, &[Mutation]) -> Vec<Option<Mutation>>) -> usize {
    let root = workspace_root();
    // One folder for the three runs, which grade the same submissions.
    let scratch = common::scratch("determinism");
    let mut runs: Vec<Run> = Vec::new();
    for _ in 0..3 {
        let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
        let mut grader = Grader::new(&gpu, &root).unwrap();
        let mut scores = Vec::new();
        for task in grader.tasks().to_vec() {
            for m in pick(&task, grader.mutations(&task.task.id)) {
                let (name, dir): (String, PathBuf) = match &m {
                    Some(m) => (m.name.clone(), mutation_submission(scratch.path(), &task, m)),
                    None => ("reference".into(), root.join("solutions")),
                };
                let options = GradeOptions {
                    hidden: true,
                    only: vec![task.task.id.clone()],
                    out: None,
                    skip_hints: true,
                    skip_combined: true,
                };
                let report = grader.grade(&Submission::open(&dir).unwrap(), &options);
                for view in &report.tasks[0].views {
                    let key = (task.task.id.clone(), name.clone(), view.view.clone(), view.output.clone());
                    scores.push((key.0, key.1, key.2, key.3, view.isolated.clone()));
                }
            }
        }
        runs.push(scores);
    }
    for (i, run) in runs.iter().enumerate().skip(1) {
        assert_eq!(run.len(), runs[0].len());
        for (a, b) in runs[0].iter().zip(run) {
            assert_eq!(a, b, "run {} differs from run 1", i + 1);
        }
    }
    runs[0].len()
}

#[test]
fn a_sample_graded_three_times_gives_identical_scores() {
    let seed: u64 = std::env::var("SHADELAB_DETERMINISM_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(5);
    println!("seed {seed} (SHADELAB_DETERMINISM_SEED overrides it)");
    let views = grade_three_times(|task, mutations| {
        // One generator per task, so the sample of a task does not depend on the tasks before it.
        let mut rng = shadelab_rng::Rng::new(
            seed ^ task.task.id.bytes().fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(b))),
        );
        let mut picked = vec![None];
        if !mutations.is_empty() {
            picked.extend((0..2).map(|_| Some(rng.pick(mutations).clone())));
        }
        picked.dedup_by(|a, b| a.as_ref().map(|m| &m.name) == b.as_ref().map(|m| &m.name));
        picked
    });
    println!("{views} view scores per run, identical in all three");
    assert!(views > 200, "the sample covers every task's views: {views}");
}

#[test]
#[ignore = "the whole mutation suite three times: minutes; run it with --ignored"]
fn the_whole_mutation_suite_graded_three_times_gives_identical_scores() {
    let views = grade_three_times(|_, mutations| mutations.iter().cloned().map(Some).collect());
    println!("{views} view scores per run, identical in all three");
}
