//! The mutation suite: every known-wrong variant must fail its task, every valid alternative
//! must pass, and a wrong variant must be told its own hint. It runs twice: all on Vulkan
//! (lavapipe), then with the submissions rendered on GL (llvmpipe) against references rendered
//! on Vulkan, and the two runs must give the same verdicts. Prints the confusion counts.

mod common;

use common::mutation_submission;

use shadelab_grade::mutation::Expect;
use shadelab_grade::report::Diagnosis;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::{Gpu, wgpu, workspace_root};
use std::path::Path;

/// One graded mutation.
#[derive(Debug, PartialEq)]
struct Verdict {
    task: String,
    mutation: String,
    passed: bool,
}

/// Grades every mutation with `grader`; returns the verdicts and what went wrong.
fn run_suite(label: &str, grader: &mut Grader, scratch: &Path) -> (Vec<Verdict>, Vec<String>) {
    let tasks: Vec<_> = grader.tasks().to_vec();
    let (mut wrong_failed, mut wrong_passed, mut valid_passed, mut valid_failed) = (0, 0, 0, 0);
    let mut problems = Vec::new();
    let mut verdicts = Vec::new();
    println!("== {label}");
    for task in &tasks {
        let t = &task.task;
        let mutations = grader.mutations(&t.id).to_vec();
        let wrong = mutations.iter().filter(|m| matches!(m.expect, Expect::Wrong { .. })).count();
        let valid = mutations.len() - wrong;
        assert!(wrong >= 5 && valid >= 2, "{}: {wrong} wrong and {valid} valid variants; want at least 5 and 2", t.id);
        for m in &mutations {
            let dir = mutation_submission(scratch, task, m);

            let options = GradeOptions { hidden: true, only: vec![t.id.clone()], out: None, skip_hints: false };
            let report = grader.grade(&Submission::open(&dir).unwrap(), &options);
            let r = &report.tasks[0];
            let worst =
                r.views.iter().max_by(|a, b| a.isolated.differing_fraction.total_cmp(&b.isolated.differing_fraction));
            let worst = worst.map_or(String::new(), |v| {
                format!(
                    "{} differ {:.2}%, mean {}",
                    v.output,
                    v.isolated.differing_fraction * 100.0,
                    v.isolated.unit.show(v.isolated.mean_error)
                )
            });
            println!(
                "{:<12} {:<40} {:<6} {:<5} {worst}  {}",
                t.id,
                m.name,
                if matches!(m.expect, Expect::Wrong { .. }) { "wrong" } else { "valid" },
                if r.passed { "pass" } else { "fail" },
                r.error.as_deref().map(|e| format!("{e}: {:?}", r.diagnostics)).unwrap_or_default(),
            );
            verdicts.push(Verdict { task: t.id.clone(), mutation: m.name.clone(), passed: r.passed });
            match (&m.expect, r.passed) {
                (Expect::Wrong { hint }, false) => {
                    wrong_failed += 1;
                    let told = match &r.diagnosis {
                        Some(Diagnosis::Cause { hint: given }) => given == hint,
                        Some(Diagnosis::Observation { candidates, .. }) => candidates.contains(hint),
                        None => false,
                    };
                    if !told {
                        problems.push(format!(
                            "{label}: {}/{}: failed, but its hint is neither the cause nor a candidate ({:?})",
                            t.id, m.name, r.diagnosis
                        ));
                    }
                }
                (Expect::Wrong { .. }, true) => {
                    wrong_passed += 1;
                    problems.push(format!("{label}: {}/{}: a wrong variant passed", t.id, m.name));
                }
                (Expect::Valid { .. }, true) => valid_passed += 1,
                (Expect::Valid { .. }, false) => {
                    valid_failed += 1;
                    problems.push(format!(
                        "{label}: {}/{}: a valid variant failed: {:?} {:?}",
                        t.id, m.name, r.error, r.diagnostics
                    ));
                }
            }
        }
    }
    println!(
        "{label}: confusion: wrong→fail {wrong_failed}, wrong→pass {wrong_passed}, valid→pass {valid_passed}, valid→fail {valid_failed}\n"
    );
    (verdicts, problems)
}

#[test]
fn every_wrong_variant_fails_and_every_valid_one_passes_on_both_backends() {
    let root = workspace_root();
    let vulkan = Gpu::on(wgpu::Backends::VULKAN).expect("a Vulkan adapter (apt-get install mesa-vulkan-drivers)");
    let gl = Gpu::on(wgpu::Backends::GL).expect("a GL adapter (apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)");
    let scratch = std::env::temp_dir().join(format!("shadelab-mutations-{}", std::process::id()));

    let mut on_vulkan = Grader::new(&vulkan, &root).unwrap();
    let (vulkan_verdicts, mut problems) = run_suite("Vulkan", &mut on_vulkan, &scratch);
    drop(on_vulkan);
    let mut across = Grader::new(&gl, &root).unwrap().with_reference_gpu(&vulkan);
    let (gl_verdicts, gl_problems) = run_suite("GL student, Vulkan reference", &mut across, &scratch);
    problems.extend(gl_problems);
    let _ = std::fs::remove_dir_all(&scratch);

    for (v, g) in vulkan_verdicts.iter().zip(&gl_verdicts) {
        if v != g {
            problems.push(format!("{}/{}: {} on Vulkan, {} across backends", v.task, v.mutation, v.passed, g.passed));
        }
    }
    assert_eq!(vulkan_verdicts.len(), gl_verdicts.len());
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
