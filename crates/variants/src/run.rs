//! Grading the generated variants: every rewrite must pass; every mutation that changes the
//! pictures must fail. A mutation that passes is probed with more views than the task has
//! (other light angles and cameras in the task's scenes) to tell why: identical everywhere
//! (equivalent: the code it changes does not reach the pictures), different but within the
//! task's tolerance everywhere, or failing a probe (a blind spot of the task's views).

use crate::ops::{Facts, Kind};
use crate::{Encoding, Source, Variant, generate};
use serde::Serialize;
use shadelab_grade::manifest::{LoadedTask, Output, Pose, ViewSpec};
use shadelab_grade::report::TaskReport;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::shader::{self, ItemKind};
use shadelab_wgsl as wgsl;
use std::path::{Path, PathBuf};

pub struct Options {
    /// Task ids (all when empty).
    pub tasks: Vec<String>,
    pub seed: u64,
    /// Rewrites per task (at least; every single rewrite is made).
    pub rewrites: usize,
    /// At most this many of each (a seeded sample), all when `None`.
    pub sample: Option<usize>,
    /// Where submission folders are written.
    pub scratch: PathBuf,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(tag = "verdict", rename_all = "snake_case")]
pub enum Verdict {
    Passed,
    Failed {
        failing_views: usize,
        worst: String,
    },
    /// Not a program: left out of every figure (for a rewrite, a fault of the generator).
    DoesNotCompile {
        message: String,
    },
    /// A mutation that passes, identical to the reference in every view and probe.
    Equivalent {
        views: usize,
    },
    /// A mutation that passes and never differs from the reference by more than a tenth of
    /// the task's per-pixel limit in any view or probe: float rounding, not a mistake the
    /// task's precision can see.
    EquivalentUpToRounding {
        largest: String,
    },
    /// A mutation that passes, differs from the reference somewhere, but within tolerance in
    /// every view and probe.
    WithinTolerance {
        largest: String,
    },
    /// A mutation that passes the task's views and fails a probe.
    BlindSpot {
        probe: String,
    },
}

#[derive(Clone, Debug, Serialize)]
pub struct Outcome {
    pub name: String,
    pub encoding: &'static str,
    pub change: String,
    #[serde(flatten)]
    pub verdict: Verdict,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct TaskFigures {
    pub task: String,
    pub rewrites: Vec<Outcome>,
    pub mutations: Vec<Outcome>,
}

impl TaskFigures {
    fn count(list: &[Outcome], f: impl Fn(&Verdict) -> bool) -> usize {
        list.iter().filter(|o| f(&o.verdict)).count()
    }

    pub fn rewrites_passed(&self) -> usize {
        Self::count(&self.rewrites, |v| *v == Verdict::Passed)
    }

    pub fn rewrites_compiled(&self) -> usize {
        Self::count(&self.rewrites, |v| !matches!(v, Verdict::DoesNotCompile { .. }))
    }

    pub fn mutations_detected(&self) -> usize {
        Self::count(&self.mutations, |v| matches!(v, Verdict::Failed { .. }))
    }

    /// Mutations shown to be equivalent: identical, or differing by rounding only.
    pub fn mutations_equivalent(&self) -> usize {
        Self::count(&self.mutations, |v| {
            matches!(v, Verdict::Equivalent { .. } | Verdict::EquivalentUpToRounding { .. })
        })
    }

    pub fn mutations_stillborn(&self) -> usize {
        Self::count(&self.mutations, |v| matches!(v, Verdict::DoesNotCompile { .. }))
    }

    /// Mutations that compile and change the pictures by more than rounding somewhere.
    pub fn mutations_effective(&self) -> usize {
        self.mutations.len() - self.mutations_stillborn() - self.mutations_equivalent()
    }

    /// Every mutation that passed the task, whatever the reason.
    pub fn survivors(&self) -> impl Iterator<Item = &Outcome> {
        self.mutations
            .iter()
            .filter(|o| !matches!(o.verdict, Verdict::Failed { .. } | Verdict::DoesNotCompile { .. } | Verdict::Passed))
    }

    pub fn detection_rate(&self) -> f64 {
        self.mutations_detected() as f64 / self.mutations_effective().max(1) as f64
    }
}

/// What the generator needs about `task`, from the reference and the manifest.
pub fn source(root: &Path, task: &LoadedTask) -> Result<Source, String> {
    let lab = task.lab();
    let t = &task.task;
    let reference = lab.load(&root.join("solutions")).map_err(|d| format!("{d:?}"))?;
    let file = reference.get(&t.file).ok_or_else(|| format!("the reference has no {}", t.file))?;
    let [function] = t.functions.as_slice() else {
        return Err(format!("{}: variants are made of one task function, not {}", t.id, t.functions.len()));
    };
    let item = shader::items(&file.text)
        .into_iter()
        .find(|i| i.kind == ItemKind::Function && i.name == *function)
        .ok_or_else(|| format!("the reference has no fn {function}"))?;
    let mut text = String::new();
    for f in lab.framework_files().iter().chain(reference.files()) {
        text.push_str(&f.text);
        text.push('\n');
    }
    let outputs: Vec<Output> =
        t.views.public.iter().chain(&t.views.hidden).flat_map(|v| task.outputs_of(v).to_vec()).collect();
    let facts = Facts {
        accepted: t.accepts.iter().filter_map(|a| Some((a.parameter.in_shaders()?.to_owned(), a.from, a.to))).collect(),
        direction_result: outputs.iter().all(|o| *o == Output::Direction),
    };
    Ok(Source { function: file.text[item.range].to_owned(), declarations: wgsl::declarations(&text), facts })
}

/// More views than the task has, in the task's own scenes: each view at other light angles
/// (the shadow lab animates) or from other cameras (the environment lab does not).
pub fn probes(task: &LoadedTask) -> Vec<ViewSpec> {
    let views: Vec<&ViewSpec> = task.task.views.public.iter().chain(&task.task.views.hidden).collect();
    let animated = task.scene.light.as_ref().is_some_and(|l| l.orbit_deg_per_s != 0.0);
    let mut out = Vec::new();
    for (k, view) in views.iter().enumerate() {
        if animated {
            for dt in [0.7, 2.9, 4.6] {
                let mut v = (*view).clone();
                v.name = format!("probe: {} at t + {dt} s", view.name);
                v.time = view.time + dt;
                out.push(v);
            }
        } else {
            let angle = (k as f64 * 2.3 + 0.4) * std::f64::consts::TAU / 7.0;
            let mut v = (*view).clone();
            v.name = format!("probe: {} from another side", view.name);
            v.camera = Some(Pose {
                position: [8.0 * angle.sin(), 3.0 * (angle * 1.7).cos(), 1.0 - 8.0 * angle.cos()],
                target: [0.0, 0.0, 1.0],
            });
            out.push(v);
        }
    }
    out
}

/// The reference's task file with `variant` in place of the task function, as the editor
/// the variant names saves it.
fn write_submission(root: &Path, dir: &Path, task: &LoadedTask, variant: &Variant) -> Result<(), String> {
    let lab = task.lab();
    let _ = std::fs::remove_dir_all(dir);
    for name in lab.files() {
        let from = root.join("solutions").join(lab.name()).join(name);
        let to = dir.join(lab.name()).join(name);
        std::fs::create_dir_all(to.parent().expect("a file has a folder")).map_err(|e| e.to_string())?;
        let text = std::fs::read_to_string(&from).map_err(|e| format!("{}: {e}", from.display()))?;
        let text = if *name == task.task.file {
            let functions: Vec<&str> = task.task.functions.iter().map(String::as_str).collect();
            shader::splice(&text, &variant.code, &functions).map_err(|e| e.to_string())?
        } else {
            text
        };
        let encoding = if *name == task.task.file { variant.encoding } else { Encoding::Utf8 };
        std::fs::write(&to, encoding.bytes(&text)).map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn worst(report: &TaskReport) -> String {
    report
        .views
        .iter()
        .filter(|v| !v.isolated.passed)
        .max_by(|a, b| a.isolated.differing_fraction.total_cmp(&b.isolated.differing_fraction))
        .map_or_else(
            || report.error.clone().unwrap_or_default(),
            |v| {
                format!(
                    "{} ({}): {:.2}% differ, mean {}",
                    v.view,
                    v.output,
                    v.isolated.differing_fraction * 100.0,
                    v.isolated.unit.show(v.isolated.mean_error)
                )
            },
        )
}

/// Grades one variant, probing a mutation that passes.
fn judge(grader: &mut Grader, root: &Path, dir: &Path, task: &LoadedTask, probed: &LoadedTask, v: &Variant) -> Verdict {
    if let Err(e) = write_submission(root, dir, task, v) {
        return Verdict::DoesNotCompile { message: e };
    }
    let Ok(submission) = Submission::open(dir) else {
        return Verdict::DoesNotCompile { message: "the folder cannot be opened".into() };
    };
    let lab = task.lab();
    let compiled = submission.shader_set(lab).and_then(|set| lab.check(&set).map(|_| ()));
    if let Err(diagnostics) = compiled {
        let message = diagnostics.first().map(ToString::to_string).unwrap_or_default();
        return Verdict::DoesNotCompile { message: message.lines().next().unwrap_or_default().to_owned() };
    }
    let options = GradeOptions { hidden: true, only: vec![], out: None, skip_hints: true, skip_combined: true };
    let report = grader.grade_task(task, &submission, &options);
    if !report.passed {
        let failing = report.views.iter().filter(|v| !v.isolated.passed).count();
        return Verdict::Failed { failing_views: failing, worst: worst(&report) };
    }
    if v.kind == Kind::Rewrite {
        return Verdict::Passed;
    }
    let probe = grader.grade_task(probed, &submission, &options);
    if let Some(failing) = probe.views.iter().find(|v| !v.isolated.passed) {
        return Verdict::BlindSpot { probe: format!("{} ({}): {}", failing.view, failing.output, worst(&probe)) };
    }
    // How far each view is from the reference, as a share of its per-pixel limit.
    let limit = |output: &str| {
        let output: Output =
            serde_json::from_value(serde_json::Value::String(output.to_owned())).expect("a report names its outputs");
        probed.task.tolerance(output).pixel
    };
    let differing =
        probe.views.iter().filter(|v| v.isolated.max_error > 0.0).max_by(|a, b| {
            (a.isolated.max_error / limit(&a.output)).total_cmp(&(b.isolated.max_error / limit(&b.output)))
        });
    let Some(v) = differing else { return Verdict::Equivalent { views: probe.views.len() } };
    let largest = format!(
        "at most {} in {} ({}), {:.2}% of pixels over the per-pixel limit",
        v.isolated.unit.show(v.isolated.max_error),
        v.view,
        v.output,
        v.isolated.differing_fraction * 100.0
    );
    if v.isolated.max_error <= 0.1 * limit(&v.output) {
        Verdict::EquivalentUpToRounding { largest }
    } else {
        Verdict::WithinTolerance { largest }
    }
}

/// Generates and grades the variants of every task `options` names, reporting progress
/// through `progress`.
pub fn run(
    grader: &mut Grader,
    root: &Path,
    options: &Options,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<TaskFigures>, String> {
    let tasks: Vec<LoadedTask> = grader
        .tasks()
        .iter()
        .filter(|t| options.tasks.is_empty() || options.tasks.contains(&t.task.id))
        .cloned()
        .collect();
    let mut figures = Vec::new();
    for task in &tasks {
        let source = source(root, task)?;
        let seed = options.seed ^ task.task.id.bytes().fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(b)));
        let (mut rewrites, mut mutations) = generate(&source, options.rewrites, seed).map_err(|e| e.to_string())?;
        if let Some(n) = options.sample {
            rewrites.truncate(n);
            mutations.truncate(n);
        }
        let mut probed = task.clone();
        probed.task.views.hidden.extend(probes(task));
        let dir = options.scratch.join(&task.task.id);
        let mut out = TaskFigures { task: task.task.id.clone(), ..Default::default() };
        for (k, v) in rewrites.iter().chain(&mutations).enumerate() {
            progress(&format!("{} {}/{}: {}", task.task.id, k + 1, rewrites.len() + mutations.len(), v.name));
            let verdict = judge(grader, root, &dir, task, &probed, v);
            let outcome =
                Outcome { name: v.name.clone(), encoding: v.encoding.name(), change: v.change.clone(), verdict };
            match v.kind {
                Kind::Rewrite => out.rewrites.push(outcome),
                Kind::Mutation => out.mutations.push(outcome),
            }
        }
        figures.push(out);
    }
    let _ = std::fs::remove_dir_all(&options.scratch);
    Ok(figures)
}

/// The figures as a report: per task the rewrites' pass rate and the mutations' detection
/// rate, then every rewrite that failed and every mutation that survived, with its reason.
pub fn report(figures: &[TaskFigures]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    writeln!(
        out,
        "{:<12} {:>17} {:>9} {:>10} {:>10} {:>9} {:>10}",
        "task", "rewrites passed", "mutants", "no-compile", "equivalent", "detected", "rate"
    )
    .unwrap();
    for f in figures {
        let stillborn = f.mutations_stillborn();
        writeln!(
            out,
            "{:<12} {:>10}/{:<6} {:>9} {:>10} {:>10} {:>5}/{:<3} {:>9.1}%",
            f.task,
            f.rewrites_passed(),
            f.rewrites_compiled(),
            f.mutations.len(),
            stillborn,
            f.mutations_equivalent(),
            f.mutations_detected(),
            f.mutations_effective(),
            f.detection_rate() * 100.0
        )
        .unwrap();
    }
    for f in figures {
        for r in f.rewrites.iter().filter(|r| r.verdict != Verdict::Passed) {
            writeln!(out, "\n{} rewrite {} [{}] {}: {:?}", f.task, r.name, r.encoding, r.change, r.verdict).unwrap();
        }
        for s in f.survivors() {
            let why = match &s.verdict {
                Verdict::Equivalent { views } => {
                    format!(
                        "equivalent: identical to the reference in all {views} views and probes (the code it changes does not reach them)"
                    )
                }
                Verdict::EquivalentUpToRounding { largest } => {
                    format!("equivalent up to rounding: {largest}, under a tenth of the per-pixel limit")
                }
                Verdict::WithinTolerance { largest } => format!("within tolerance everywhere: {largest}"),
                Verdict::BlindSpot { probe } => format!("blind spot: passes the task's views, fails {probe}"),
                _ => String::new(),
            };
            writeln!(out, "\n{} survivor {} {}\n  {why}", f.task, s.name, s.change).unwrap();
        }
    }
    out
}
