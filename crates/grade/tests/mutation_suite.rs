//! The mutation suite: every known-wrong variant must fail its task, every valid alternative
//! must pass, and a wrong variant must be told its own hint (as the cause, or among the
//! candidates when its pictures do not single it out). All of it is graded on Vulkan
//! (lavapipe); then, with the submissions on GL (llvmpipe) against references on Vulkan, every
//! valid variant, every wrong one that failed within four times a limit on Vulkan (the ones a
//! backend difference could flip) and a seeded third of the rest, and the verdicts must be the
//! same. Prints the confusion counts and what the GL run covered.

mod common;

use common::mutation_submission;

use shadelab_grade::manifest::{LoadedTask, Output};
use shadelab_grade::mutation::{Expect, Mutation};
use shadelab_grade::report::{Diagnosis, TaskReport};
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

/// How far the most clearly failing view of a report is past its limits: 1 is on the limit.
fn margin(task: &LoadedTask, report: &TaskReport) -> f64 {
    report
        .views
        .iter()
        .map(|v| {
            let output: Output = serde_json::from_value(serde_json::Value::String(v.output.clone())).unwrap();
            let t = task.task.tolerance(output);
            f64::from(v.isolated.differing_fraction / t.fraction).max(f64::from(v.isolated.mean_error / t.mean))
        })
        .fold(0.0, f64::max)
}

/// Grades `mutations` with `grader`; returns the verdicts with each one's margin, and what
/// went wrong.
fn run_suite(
    label: &str,
    grader: &mut Grader,
    scratch: &Path,
    mutations: &[(LoadedTask, Mutation)],
) -> (Vec<(Verdict, f64)>, Vec<String>) {
    let (mut wrong_failed, mut wrong_passed, mut valid_passed, mut valid_failed) = (0, 0, 0, 0);
    let mut problems = Vec::new();
    let mut verdicts = Vec::new();
    println!("== {label}");
    for (task, m) in mutations {
        let t = &task.task;
        let dir = mutation_submission(scratch, task, m);
        let options =
            GradeOptions { hidden: true, only: vec![t.id.clone()], out: None, skip_hints: false, skip_combined: true };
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
        let margin = margin(task, r);
        println!(
            "{:<12} {:<40} {:<6} {:<5} x{margin:<7.2} {worst}  {}",
            t.id,
            m.name,
            if matches!(m.expect, Expect::Wrong { .. }) { "wrong" } else { "valid" },
            if r.passed { "pass" } else { "fail" },
            r.error.as_deref().map(|e| format!("{e}: {:?}", r.diagnostics)).unwrap_or_default(),
        );
        verdicts.push((Verdict { task: t.id.clone(), mutation: m.name.clone(), passed: r.passed }, margin));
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
    let scratch = common::scratch("mutations");

    let mut on_vulkan = Grader::new(&vulkan, &root).unwrap();
    let all: Vec<(LoadedTask, Mutation)> = on_vulkan
        .tasks()
        .to_vec()
        .into_iter()
        .flat_map(|t| on_vulkan.mutations(&t.task.id).iter().map(|m| (t.clone(), m.clone())).collect::<Vec<_>>())
        .collect();
    for task in on_vulkan.tasks() {
        let ms = on_vulkan.mutations(&task.task.id);
        let wrong = ms.iter().filter(|m| matches!(m.expect, Expect::Wrong { .. })).count();
        let valid = ms.len() - wrong;
        assert!(wrong >= 5 && valid >= 2, "{}: {wrong} wrong and {valid} valid variants", task.task.id);
    }
    let (vulkan_verdicts, mut problems) = run_suite("Vulkan", &mut on_vulkan, scratch.path(), &all);
    drop(on_vulkan);

    let seed: u64 = std::env::var("SHADELAB_GL_SAMPLE_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    let mut rng = shadelab_rng::Rng::new(seed);
    let chosen: Vec<usize> = (0..all.len())
        .filter(|&i| {
            let (verdict, margin) = &vulkan_verdicts[i];
            let valid = matches!(all[i].1.expect, Expect::Valid { .. });
            let near = !verdict.passed && *margin < 4.0;
            // A seeded third of the rest; drawn for every index so a seed names one sample.
            let sampled = rng.below(3) == 0;
            valid || near || sampled
        })
        .collect();
    let subset: Vec<(LoadedTask, Mutation)> = chosen.iter().map(|&i| all[i].clone()).collect();
    let valid = subset.iter().filter(|(_, m)| matches!(m.expect, Expect::Valid { .. })).count();
    let near = chosen.iter().filter(|&&i| !vulkan_verdicts[i].0.passed && vulkan_verdicts[i].1 < 4.0).count();
    println!(
        "GL run (seed {seed}, SHADELAB_GL_SAMPLE_SEED overrides it): {} of {} variants: {valid} valid, {near} wrong within 4x a limit, the rest sampled",
        subset.len(),
        all.len()
    );
    let mut across = Grader::new(&gl, &root).unwrap().with_reference_gpu(&vulkan);
    let (gl_verdicts, gl_problems) = run_suite("GL student, Vulkan reference", &mut across, scratch.path(), &subset);
    problems.extend(gl_problems);

    for (&i, (g, _)) in chosen.iter().zip(&gl_verdicts) {
        let v = &vulkan_verdicts[i].0;
        if v != g {
            problems.push(format!("{}/{}: {} on Vulkan, {} across backends", v.task, v.mutation, v.passed, g.passed));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
