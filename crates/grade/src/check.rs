//! What a view of a task is judged from, and the verdict: the renders it needs, each render's
//! request, the splice of the student's functions into the reference, the comparison with
//! the task's tolerance, and the hint a failing task's pictures earn. Nothing here renders or
//! waits, so the grader (which renders and waits) and the browser's Check (which renders and
//! is called back when a picture arrives) judge by the same rules.

use crate::manifest::{LoadedTask, Output, Tolerance, ViewSpec};
use crate::metric::{self, Background, Comparison, ShadowRegions};
use crate::mutation::{Expect, Mutation};
use crate::report::Diagnosis;
use shadelab_render::scene::Camera;
use shadelab_render::shader::{
    Diagnostic, ItemKind, NamedText, ShaderSet, SourceFile, SpliceError, items, line_column, splice_files,
};
use shadelab_render::{FloatImage, Lab, Msaa, RenderRequest, Scene};
use std::path::Path;
use std::sync::Arc;

/// One output of one view of a task: rendered from the reference in every scene of
/// [`ViewCheck::scenes`] and from the student's functions in the first, then compared.
#[derive(Clone, Debug)]
pub struct ViewCheck<'a> {
    pub view: &'a ViewSpec,
    /// An instructor-only view.
    pub hidden: bool,
    pub output: Output,
    /// The view's scene, then the same scene at the ends of every range the task accepts
    /// (every corner, for several): a render between the reference's at the ends passes.
    pub scenes: Vec<Scene>,
    pub tolerance: Tolerance,
    /// The colours that carry no quantity in this view's pictures.
    pub background: Background,
    size: [u32; 2],
    pcf: bool,
}

/// A view's verdict: the comparison in the output's unit, and what a student reads about a
/// failure.
pub struct Judged {
    pub comparison: Comparison,
    pub feedback: Option<String>,
}

impl LoadedTask {
    /// What the task is judged on: every output of every public view, and of the hidden ones
    /// when `hidden` is set, in the manifest's order.
    pub fn checks(&self, hidden: bool) -> Vec<ViewCheck<'_>> {
        let mut checks = Vec::new();
        for (view, is_hidden) in self.views(hidden) {
            let (_, scene) = self.scene_of(view);
            let mut scenes = vec![scene.clone()];
            for accepted in &self.task.accepts {
                let ends: Vec<Scene> = scenes
                    .iter()
                    .flat_map(|s| [accepted.from, accepted.to].map(|v| accepted.parameter.apply(s, v)))
                    .flatten()
                    .collect();
                scenes.extend(ends);
            }
            let background = Background::new(scene.clear_color.map(|c| c as f32));
            for &output in self.outputs_of(view) {
                checks.push(ViewCheck {
                    view,
                    hidden: is_hidden,
                    output,
                    scenes: scenes.clone(),
                    tolerance: self.task.tolerance(output),
                    background,
                    size: self.task.size,
                    pcf: view.pcf.unwrap_or(self.task.pcf),
                });
            }
        }
        checks
    }
}

impl ViewCheck<'_> {
    /// The scene the student's functions are rendered in (the reference's first).
    pub fn scene(&self) -> &Scene {
        &self.scenes[0]
    }

    /// The render request of this view in `scene` (one of [`ViewCheck::scenes`]): the view's
    /// camera, time, filtering and PCF switch (the task's unless the view sets it) at the
    /// task's size. Quantities render with one sample per pixel.
    pub fn request(&self, scene: &Scene) -> RenderRequest {
        let view = self.view;
        let mut request = RenderRequest::new(scene, self.size[0], self.size[1], view.time);
        request.view = self.output.view();
        request.mip_debug = self.output == Output::MipLevel;
        request.pcf = Some(self.pcf);
        request.sampling = view.sampling;
        if self.output.is_quantity() {
            request.msaa = Msaa::Off;
        }
        request.camera =
            view.camera.as_ref().map(|p| Camera { position: p.position, target: p.target, ..scene.camera.clone() });
        request
    }

    /// Whether `student` passes against the reference's renders (in [`ViewCheck::scenes`]'
    /// order), and what a student reads when it does not.
    pub fn judge(&self, references: &[&FloatImage], student: &FloatImage) -> Judged {
        let comparison = metric::compare(self.output, references, student, &self.tolerance, self.background);
        let feedback =
            (!comparison.scores.passed).then(|| self.feedback(references[0], student, &comparison)).flatten();
        Judged { comparison, feedback }
    }

    /// Whether a known mistake's render of this view (in its own scene, [`ViewCheck::scene`])
    /// is the student's, within the task's tolerance: the test of a hint.
    pub fn reproduces(&self, mistake: &FloatImage, student: &FloatImage) -> bool {
        let scores = metric::compare(self.output, &[mistake], student, &self.tolerance, self.background).scores;
        if !scores.passed {
            log::debug!("a known mistake does not give view `{}` ({}): {scores:?}", self.view.name, self.output.name());
        }
        scores.passed
    }

    fn feedback(&self, reference: &FloatImage, student: &FloatImage, comparison: &Comparison) -> Option<String> {
        if self.output == Output::ShadowTerm
            && let Some(text) = ShadowRegions::new(reference, student, self.background).describe()
        {
            return Some(text);
        }
        metric::describe_difference(comparison, reference.width, &self.tolerance)
    }
}

/// The reference with `task`'s functions taken from `student` (files by name), with the
/// student's own items they use. The task's file is shown as `path` (the student's file, so
/// that errors point into it), or keeps the reference's path when `path` is `None`.
pub fn splice(
    reference: &ShaderSet,
    lab: Lab,
    task: &LoadedTask,
    student: &[NamedText],
    path: Option<&Path>,
) -> Result<ShaderSet, SpliceError> {
    let functions: Vec<&str> = task.task.functions.iter().map(String::as_str).collect();
    let names: Vec<String> = reference.files().iter().map(|f| file_name(&f.path)).collect();
    let ours: Vec<NamedText> =
        reference.files().iter().zip(&names).map(|(f, name)| NamedText { name, text: &f.text }).collect();
    let framework = lab.framework_files();
    let framework_names: Vec<String> = framework.iter().map(|f| f.path.display().to_string()).collect();
    let framework: Vec<NamedText> =
        framework.iter().zip(&framework_names).map(|(f, name)| NamedText { name, text: &f.text }).collect();
    let texts = splice_files(&ours, student, &framework, &task.task.file, &functions)?;
    let files = reference
        .files()
        .iter()
        .zip(texts)
        .zip(&names)
        .map(|((f, text), name)| {
            if text == f.text {
                return Arc::clone(f);
            }
            let path = match path {
                Some(p) if *name == task.task.file => p.to_owned(),
                _ => f.path.clone(),
            };
            Arc::new(SourceFile { path, text, kind: f.kind })
        })
        .collect();
    Ok(ShaderSet::from_files(&reference.root, &reference.lab, files))
}

/// Why `task` is not judged, when the compiler refuses its functions as the student wrote
/// them: one of them is defined more than once in one of the student's files (the compiler
/// refuses the file, where a splice would take one of the definitions), or `errors`, the compiler's
/// errors in the student's own lab, lie inside one of them (put into the reference the
/// function might compile, next to the reference's helpers). Errors elsewhere in the files
/// fail the tasks whose functions they are in, not this one, which is judged in the
/// reference as always; the report lists them all.
pub fn refused_by_compiler(task: &LoadedTask, student: &ShaderSet, errors: &[Diagnostic]) -> Option<String> {
    let functions = |text: &str| -> Vec<(String, std::ops::Range<u32>)> {
        items(text)
            .into_iter()
            .filter(|i| i.kind == ItemKind::Function && task.task.functions.contains(&i.name))
            .map(|i| (i.name, line_column(text, i.range.start).0..line_column(text, i.range.end).0 + 1))
            .collect()
    };
    for file in student.files() {
        let defined = functions(&file.text);
        for name in &task.task.functions {
            let lines: Vec<String> =
                defined.iter().filter(|(n, _)| n == name).map(|(_, lines)| lines.start.to_string()).collect();
            if lines.len() > 1 {
                let file_name = file.path.file_name().unwrap_or_default().to_string_lossy();
                return Some(format!(
                    "`{name}` is defined {} times in {file_name} (lines {}): the compiler refuses that, so the \
                     task is not judged",
                    lines.len(),
                    lines.join(", ")
                ));
            }
        }
    }
    errors.iter().find_map(|error| {
        let file = student.files().iter().find(|f| f.path == error.path)?;
        let name = crate::class::function_at(&file.text, error.line).filter(|n| task.task.functions.contains(n))?;
        Some(format!("`{name}` does not compile in your file, so the task is not judged: {error}"))
    })
}

/// The reference with the task's functions taken from the student's whole lab: what a task's
/// verdict is rendered from, so that other tasks' mistakes cannot fail it.
pub fn isolate(reference: &ShaderSet, task: &LoadedTask, student: &ShaderSet) -> Result<ShaderSet, SpliceError> {
    let files: Vec<(String, &Arc<SourceFile>)> = student.files().iter().map(|f| (file_name(&f.path), f)).collect();
    let named: Vec<NamedText> = files.iter().map(|(name, f)| NamedText { name, text: &f.text }).collect();
    let shown = student.get(&task.task.file).map(|f| f.path.clone());
    splice(reference, task.lab(), task, &named, shown.as_deref())
}

/// A task's known mistakes, as (hint, text of the task's file), in the suite's order.
pub fn mistakes(mutations: &[Mutation]) -> Vec<(&str, &str)> {
    mutations
        .iter()
        .filter_map(|m| match &m.expect {
            Expect::Wrong { hint } => Some((hint.as_str(), m.text.as_str())),
            Expect::Valid { .. } => None,
        })
        .collect()
}

/// The order to try a known mistake on the student's views, stopping at the first it does
/// not reproduce, as indices into `outputs` (each view's output): the quantities before the
/// pictures, since FLIP costs the most to compare.
pub fn trial_order(outputs: impl IntoIterator<Item = Output>) -> Vec<usize> {
    let (quantities, pictures): (Vec<_>, Vec<_>) =
        outputs.into_iter().enumerate().partition(|(_, output)| *output != Output::Final);
    quantities.into_iter().chain(pictures).map(|(i, _)| i).collect()
}

/// What a failing task's pictures say: `student` is each check with the student's picture,
/// `candidates` the hints of the known mistakes that reproduce every one (a hint given twice
/// counts once). A cause is named only when exactly one mistake does and the pictures are not
/// ones that many mistakes give (an empty depth map, nothing in shadow, one flat colour): then
/// the picture is described and the mistakes that give it are listed.
pub fn diagnosis(
    task: &LoadedTask,
    student: &[(&ViewCheck, &FloatImage)],
    candidates: Vec<String>,
) -> Option<Diagnosis> {
    // Each view's first output is what the task is mainly judged on.
    let firsts: Vec<_> =
        student.iter().filter(|(check, _)| task.outputs_of(check.view).first() == Some(&check.output)).collect();
    let degenerate =
        |(check, image): &&(&ViewCheck, &FloatImage)| metric::degenerate(check.output, image, check.background);
    let observation = firsts.first().and_then(degenerate).filter(|_| firsts.iter().all(|c| degenerate(c).is_some()));
    let mut seen = std::collections::HashSet::new();
    let mut candidates = candidates;
    candidates.retain(|hint| seen.insert(hint.clone()));
    match (observation, candidates.len()) {
        (None, 0) => None,
        (None, 1) => Some(Diagnosis::Cause { hint: candidates.remove(0) }),
        (None, _) => Some(Diagnosis::Observation {
            observation: "the pictures match several known mistakes, which give the same pictures".into(),
            candidates,
        }),
        (Some(observation), _) => Some(Diagnosis::Observation { observation: observation.to_owned(), candidates }),
    }
}

fn file_name(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}
