//! A fixed-seed sample of the generated variants of every task, graded: every rewrite passes,
//! and every mutation either fails or is shown to be equivalent or within the task's
//! tolerance in every view and probe (none passes the task's views while failing a probe).
//! The seed is printed and can be changed with SHADELAB_VARIANTS_SEED; the full run is
//! `cargo run --release -p shadelab-variants`.

use shadelab_grade::Grader;
use shadelab_render::{Gpu, workspace_root};
use shadelab_variants::run::{self, Options, Verdict};

#[test]
fn a_sample_of_rewrites_passes_and_of_mutations_fails() {
    let seed = std::env::var("SHADELAB_VARIANTS_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(7);
    println!("seed {seed} (SHADELAB_VARIANTS_SEED overrides it)");
    let root = workspace_root();
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    println!("adapter: {}", gpu.summary());
    let mut grader = Grader::new(&gpu, &root).unwrap();
    let scratch = tempfile::tempdir().unwrap();
    let options = Options { tasks: vec![], seed, rewrites: 20, sample: Some(3), scratch: scratch.path().to_owned() };
    let figures = run::run(&mut grader, &root, &options, &mut |_| {}).unwrap();
    print!("{}", run::report(&figures));
    assert_eq!(figures.len(), grader.tasks().len(), "every task is varied");
    let mut problems = Vec::new();
    for f in &figures {
        assert!(!f.rewrites.is_empty() && !f.mutations.is_empty(), "{}: nothing generated", f.task);
        for r in &f.rewrites {
            if r.verdict != Verdict::Passed {
                problems.push(format!("{}: rewrite {} {}: {:?}", f.task, r.name, r.change, r.verdict));
            }
        }
        for m in &f.mutations {
            if matches!(m.verdict, Verdict::BlindSpot { .. } | Verdict::Passed) {
                problems.push(format!("{}: mutation {} {}: {:?}", f.task, m.name, m.change, m.verdict));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
