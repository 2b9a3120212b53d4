//! The mutation suite: every known-wrong variant must fail its task, every valid alternative
//! must pass, and a wrong variant must be told its own hint. Prints the confusion counts.

mod common;

use common::copy_dir;

use shadelab_grade::mutation::Expect;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::shader::items::splice;
use shadelab_render::{Gpu, workspace_root};

#[test]
fn every_wrong_variant_fails_and_every_valid_one_passes() {
    let root = workspace_root();
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    let mut grader = Grader::new(&gpu, &root).unwrap();
    let scratch = std::env::temp_dir().join(format!("shadelab-mutations-{}", std::process::id()));
    let tasks: Vec<_> = grader.tasks().to_vec();

    let (mut wrong_failed, mut wrong_passed, mut valid_passed, mut valid_failed) = (0, 0, 0, 0);
    let mut problems = Vec::new();
    for task in &tasks {
        let t = &task.task;
        let mutations = grader.mutations(&t.id).to_vec();
        let wrong = mutations.iter().filter(|m| matches!(m.expect, Expect::Wrong { .. })).count();
        let valid = mutations.len() - wrong;
        assert!(wrong >= 5 && valid >= 2, "{}: {wrong} wrong and {valid} valid variants; want at least 5 and 2", t.id);
        for m in &mutations {
            let dir = scratch.join(&t.id).join(&m.name);
            copy_dir(&root.join("solutions"), &dir);
            let file = dir.join(task.lab()).join(&t.file);
            let functions: Vec<&str> = t.functions.iter().map(String::as_str).collect();
            let spliced = splice(&std::fs::read_to_string(&file).unwrap(), &m.text, &functions).unwrap();
            std::fs::write(&file, spliced).unwrap();

            let options = GradeOptions { hidden: true, only: vec![t.id.clone()], out: None, skip_hints: false };
            let report = grader.grade(&Submission::open(&dir).unwrap(), &options);
            let r = &report.tasks[0];
            let worst_mean = r.views.iter().map(|v| v.isolated.flip_mean).fold(0.0, f32::max);
            let worst_share = r.views.iter().map(|v| v.isolated.differing_fraction).fold(0.0, f32::max);
            println!(
                "{:<12} {:<40} {:<6} {:<5} FLIP mean <= {worst_mean:.4}, differing <= {:.2}%  {}",
                t.id,
                m.name,
                if matches!(m.expect, Expect::Wrong { .. }) { "wrong" } else { "valid" },
                if r.passed { "pass" } else { "fail" },
                worst_share * 100.0,
                r.error.as_deref().map(|e| format!("{e}: {:?}", r.diagnostics)).unwrap_or_default(),
            );
            match (&m.expect, r.passed) {
                (Expect::Wrong { hint }, false) => {
                    wrong_failed += 1;
                    if !r.hints.contains(hint) {
                        problems.push(format!(
                            "{}/{}: failed, but its hint was not given (hints: {:?})",
                            t.id, m.name, r.hints
                        ));
                    }
                }
                (Expect::Wrong { .. }, true) => {
                    wrong_passed += 1;
                    problems.push(format!("{}/{}: a wrong variant passed", t.id, m.name));
                }
                (Expect::Valid { .. }, true) => valid_passed += 1,
                (Expect::Valid { .. }, false) => {
                    valid_failed += 1;
                    problems.push(format!(
                        "{}/{}: a valid variant failed: {:?} {:?}",
                        t.id, m.name, r.error, r.diagnostics
                    ));
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    println!(
        "\nconfusion: wrong→fail {wrong_failed}, wrong→pass {wrong_passed}, valid→pass {valid_passed}, valid→fail {valid_failed}"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
