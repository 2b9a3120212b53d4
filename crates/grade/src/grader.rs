//! Grading one submission: every task's functions swapped into the reference (so other tasks'
//! mistakes cannot fail it), rendered from each of the task's views, compared with the
//! reference render.

use crate::manifest::{LoadedTask, Output, ViewSpec, load_tasks};
use crate::metric::{self, Comparison, ShadowRegions};
use crate::mutation::{self, Expect, Mutation};
use crate::report::{Report, TaskReport, ViewReport};
use crate::submission::Submission;
use shadelab_render::lab::CheckedPrograms;
use shadelab_render::scene::Camera;
use shadelab_render::shader::items::splice;
use shadelab_render::shader::{ShaderSet, SourceFile};
use shadelab_render::{Gpu, Lab, RenderRequest, Renderer};
use std::collections::HashMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    #[error(transparent)]
    Manifest(#[from] crate::manifest::ManifestError),
    #[error("{0}")]
    Other(String),
}

/// Which tasks and views to grade, and where to put images.
#[derive(Clone, Debug, Default)]
pub struct GradeOptions {
    /// Grade the instructor-only views too.
    pub hidden: bool,
    /// Only these task ids (all when empty).
    pub only: Vec<String>,
    /// Write student, reference and difference PNGs per view here.
    pub out: Option<PathBuf>,
    /// Verdicts only: do not render the known mistakes to find hints (the workbench's live
    /// task status).
    pub skip_hints: bool,
}

#[derive(Clone)]
struct Rendered {
    image: image::RgbaImage,
    millis: f64,
}

/// A shader set with a fingerprint of its text, so renders of it can be cached.
#[derive(Clone)]
struct Variant {
    set: ShaderSet,
    key: u64,
}

impl Variant {
    fn new(set: ShaderSet) -> Self {
        let mut h = DefaultHasher::new();
        set.lab.hash(&mut h);
        for f in set.files() {
            (&f.path, &f.text).hash(&mut h);
        }
        Self { key: h.finish(), set }
    }
}

/// Which adapter renders a variant: the student's code, or the reference and the known
/// mistakes (another adapter only after [`Grader::with_reference_gpu`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Side {
    Student,
    Reference,
}

pub struct Grader {
    gpu: Gpu,
    /// Renders the reference and the known mistakes when they should come from another
    /// adapter than the student's renders: how verdicts are shown to hold across backends.
    reference_gpu: Option<Gpu>,
    root: PathBuf,
    tasks: Vec<LoadedTask>,
    mutations: HashMap<String, Vec<Mutation>>,
    references: HashMap<Lab, Variant>,
    renderers: HashMap<(String, Side), (Renderer, Option<u64>)>,
    /// Renders by (variant, scene, view, output): references are made once per run, however
    /// many submissions, and so are renders of known mistakes.
    cache: HashMap<u64, Result<Rendered, Vec<String>>>,
    /// Where reference and known-mistake renders persist between runs (and between the
    /// processes of a batch), keyed by their content, the renderer's version and the adapter.
    cache_dir: Option<PathBuf>,
}

impl Grader {
    /// Loads the tasks under `root/tasks`, the reference under `root/solutions`, the assets
    /// under `root/assets`.
    pub fn new(gpu: &Gpu, root: &Path) -> Result<Self, SetupError> {
        let tasks = load_tasks(&root.join("tasks"))?;
        let mut mutations = HashMap::new();
        let mut references = HashMap::new();
        for t in &tasks {
            mutations
                .insert(t.task.id.clone(), mutation::load(&root.join("tasks"), &t.task.id).map_err(SetupError::Other)?);
            let lab = Lab::from_name(t.lab()).map_err(SetupError::Other)?;
            if let std::collections::hash_map::Entry::Vacant(slot) = references.entry(lab) {
                let set = lab
                    .load(&root.join("solutions"))
                    .map_err(|d| SetupError::Other(format!("reference: {}", join(&d))))?;
                slot.insert(Variant::new(set));
            }
        }
        Ok(Self {
            gpu: gpu.clone(),
            reference_gpu: None,
            root: root.to_owned(),
            tasks,
            mutations,
            references,
            renderers: HashMap::new(),
            cache: HashMap::new(),
            cache_dir: None,
        })
    }

    /// Keeps reference and known-mistake renders in `dir` across runs.
    pub fn with_cache_dir(mut self, dir: PathBuf) -> Self {
        self.cache_dir = Some(dir);
        self
    }

    /// Renders the reference and the known mistakes on `gpu`, the student's code on the
    /// grader's own adapter.
    pub fn with_reference_gpu(mut self, gpu: &Gpu) -> Self {
        self.reference_gpu = Some(gpu.clone());
        self
    }

    /// Makes new devices for lost ones, so that the next task (and submission) carries on.
    /// Returns why a device was lost, if one was. Renders that failed with it are forgotten;
    /// finished ones stay valid.
    fn replace_lost_devices(&mut self) -> Option<String> {
        let mut why = None;
        for (gpu, side) in [(Some(&mut self.gpu), Side::Student), (self.reference_gpu.as_mut(), Side::Reference)] {
            let Some(gpu) = gpu else { continue };
            let Some(reason) = gpu.lost() else { continue };
            match gpu.recreate() {
                Ok(fresh) => *gpu = fresh,
                Err(e) => log::error!("cannot re-create the lost device: {e}"),
            }
            self.renderers.retain(|(_, s), _| *s != side);
            why = Some(reason);
        }
        if why.is_some() {
            self.cache.retain(|_, rendered| rendered.is_ok());
        }
        why
    }

    /// The adapter of `side`, and the side whose renders it shares: one adapter renders both
    /// sides unless a reference adapter was given.
    fn adapter(&self, side: Side) -> (&Gpu, Side) {
        match (&self.reference_gpu, side) {
            (Some(gpu), Side::Reference) => (gpu, Side::Reference),
            _ => (&self.gpu, Side::Student),
        }
    }

    pub fn tasks(&self) -> &[LoadedTask] {
        &self.tasks
    }

    pub fn mutations(&self, task: &str) -> &[Mutation] {
        self.mutations.get(task).map_or(&[], Vec::as_slice)
    }

    pub fn grade(&mut self, submission: &Submission, options: &GradeOptions) -> Report {
        let tasks: Vec<LoadedTask> = self
            .tasks
            .iter()
            .filter(|t| options.only.is_empty() || options.only.contains(&t.task.id))
            .cloned()
            .collect();
        let mut reports = Vec::new();
        for task in &tasks {
            let mut report = self.grade_task(task, submission, options);
            if let Some(why) = self.replace_lost_devices() {
                report.passed = false;
                report.score = 0.0;
                report.error = Some(format!("the graphics device was lost while this task was graded ({why})"));
            }
            reports.push(report);
        }
        let mut adapter = self.gpu.summary().to_string();
        if let Some(reference) = &self.reference_gpu {
            adapter = format!("{adapter}; reference on {}", reference.summary());
        }
        Report { submission: submission.root().display().to_string(), adapter, tasks: reports }
    }

    fn grade_task(&mut self, task: &LoadedTask, submission: &Submission, options: &GradeOptions) -> TaskReport {
        let t = &task.task;
        let mut report = TaskReport {
            id: t.id.clone(),
            title: t.title.clone(),
            passed: false,
            score: 0.0,
            views: Vec::new(),
            error: None,
            diagnostics: Vec::new(),
            hints: Vec::new(),
        };
        let lab = match Lab::from_name(task.lab()) {
            Ok(lab) => lab,
            Err(e) => {
                report.error = Some(e);
                return report;
            }
        };
        let student = match submission.shader_set(lab) {
            Ok(set) => set,
            Err(diagnostics) => {
                report.error = Some("the submission's files for this lab cannot be read".into());
                report.diagnostics = diagnostics.iter().map(ToString::to_string).collect();
                return report;
            }
        };
        // The student's whole lab, for the diagnostics (they point into the student's own
        // files) and the combined render.
        let combined = match CheckedPrograms::check(&student) {
            Ok(_) => Some(Variant::new(student.clone())),
            Err(diagnostics) => {
                report.diagnostics = diagnostics.iter().map(ToString::to_string).collect();
                None
            }
        };
        let isolated = match self.isolate(lab, &student, task) {
            Ok(v) => v,
            Err(e) => {
                report.error = Some(e);
                return report;
            }
        };

        let reference_variant = self.references[&lab].clone();
        let mut student_renders = Vec::new();
        for (view, hidden) in task.views(options.hidden) {
            for &output in &t.outputs {
                let reference = match self.render_persistent(task, &reference_variant, view, output) {
                    Ok(r) => r,
                    Err(e) => {
                        report.error = Some(format!("the reference does not render: {}", e.join("; ")));
                        return report;
                    }
                };
                let student = match self.render(Side::Student, task, &isolated, view, output) {
                    Ok(r) => r,
                    Err(e) => {
                        report.error = Some("the task's functions do not compile together with the reference".into());
                        if report.diagnostics.is_empty() {
                            report.diagnostics = e;
                        }
                        return report;
                    }
                };
                let threshold = t.threshold(output);
                let comparison = metric::compare(&reference.image, &student.image, &threshold);
                let feedback = (!comparison.scores.passed)
                    .then(|| feedback(task, output, &reference, &student, &comparison))
                    .flatten();
                let combined_scores = combined.as_ref().and_then(|c| {
                    let r = self.render(Side::Student, task, c, view, output).ok()?;
                    Some(metric::compare(&reference.image, &r.image, &threshold).scores)
                });
                let images = options.out.as_ref().and_then(|dir| {
                    write_images(dir, &t.id, &view.name, output, &student.image, &reference.image, &comparison.heat_map)
                        .map_err(|e| log::error!("cannot write images: {e}"))
                        .ok()
                });
                report.views.push(ViewReport {
                    view: view.name.clone(),
                    hidden,
                    output: output.name().to_owned(),
                    isolated: comparison.scores,
                    combined: combined_scores,
                    student_ms: student.millis,
                    reference_ms: reference.millis,
                    feedback,
                    images,
                });
                student_renders.push((view.clone(), output, student));
            }
        }
        let passed = report.views.iter().filter(|v| v.isolated.passed).count();
        report.score = passed as f64 / report.views.len().max(1) as f64;
        report.passed = passed == report.views.len();
        if !report.passed && !options.skip_hints {
            report.hints = self.hints(lab, task, &student_renders);
        }
        report
    }

    /// The reference with the task's functions taken from the student's file (plus the
    /// student's own helper functions and constants).
    fn isolate(&self, lab: Lab, student: &ShaderSet, task: &LoadedTask) -> Result<Variant, String> {
        let t = &task.task;
        let student_file = student.get(&t.file).ok_or_else(|| format!("the submission has no {}", t.file))?;
        self.splice_into_reference(lab, &t.file, &student_file.text, &t.functions, Some(&student_file.path))
    }

    /// The reference with `functions` taken from `text`; the spliced file is shown as `path`
    /// (the student's file), or keeps the reference's path when `path` is `None`.
    fn splice_into_reference(
        &self,
        lab: Lab,
        file: &str,
        text: &str,
        functions: &[String],
        path: Option<&Path>,
    ) -> Result<Variant, String> {
        let reference = &self.references[&lab].set;
        let functions: Vec<&str> = functions.iter().map(String::as_str).collect();
        let files = reference
            .files()
            .iter()
            .map(|f| {
                if f.path.file_name().is_some_and(|n| n == file) {
                    let spliced = splice(&f.text, text, &functions)?;
                    let path = path.map_or_else(|| f.path.clone(), Path::to_owned);
                    Ok(Arc::new(SourceFile { path, text: spliced, kind: f.kind }))
                } else {
                    Ok(Arc::clone(f))
                }
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Variant::new(ShaderSet::from_files(&reference.root, &reference.lab, files)))
    }

    /// Known mistakes whose renders the student's match in every view.
    fn hints(&mut self, lab: Lab, task: &LoadedTask, student: &[(ViewSpec, Output, Rendered)]) -> Vec<String> {
        let wrong: Vec<(String, String)> = self
            .mutations(&task.task.id)
            .iter()
            .filter_map(|m| match &m.expect {
                Expect::Wrong { hint } => Some((hint.clone(), m.text.clone())),
                Expect::Valid { .. } => None,
            })
            .collect();
        let mut hints = Vec::new();
        for (hint, text) in wrong {
            let Ok(variant) = self.splice_into_reference(lab, &task.task.file, &text, &task.task.functions, None)
            else {
                continue;
            };
            let matches = student.iter().all(|(view, output, rendered)| {
                self.render_persistent(task, &variant, view, *output).is_ok_and(|m| {
                    metric::compare(&m.image, &rendered.image, &task.task.threshold(*output)).scores.passed
                })
            });
            if matches {
                hints.push(hint);
            }
        }
        hints
    }

    /// [`Grader::render`], also kept on disk when the grader has a cache folder: for the
    /// reference and the known mistakes, which every submission of a class needs.
    fn render_persistent(
        &mut self,
        task: &LoadedTask,
        variant: &Variant,
        view: &ViewSpec,
        output: Output,
    ) -> Result<Rendered, Vec<String>> {
        let (gpu, side) = self.adapter(Side::Reference);
        let key = render_key(side, task, variant, view, output);
        if let Some(hit) = self.cache.get(&key) {
            return hit.clone();
        }
        let files = self.cache_dir.as_ref().map(|dir| {
            let mut h = DefaultHasher::new();
            (key, env!("CARGO_PKG_VERSION"), gpu.summary().to_string()).hash(&mut h);
            let stem = format!("{:016x}", h.finish());
            (dir.join(format!("{stem}.png")), dir.join(format!("{stem}.ms")))
        });
        if let Some((png, ms)) = &files
            && let (Ok(image), Ok(millis)) = (image::open(png), std::fs::read_to_string(ms))
            && let Ok(millis) = millis.trim().parse()
        {
            let rendered = Rendered { image: image.to_rgba8(), millis };
            self.cache.insert(key, Ok(rendered.clone()));
            return Ok(rendered);
        }
        let result = self.render(side, task, variant, view, output);
        if let (Some((png, ms)), Ok(rendered)) = (&files, &result) {
            // A cache that cannot be written only costs time.
            let stored =
                png.parent().map_or(Ok(()), std::fs::create_dir_all).ok().and_then(|()| rendered.image.save(png).ok());
            if stored.is_some() {
                let _ = std::fs::write(ms, rendered.millis.to_string());
            }
        }
        result
    }

    /// Renders (or recalls) `variant` for one view and output of `task` on `side`'s adapter.
    fn render(
        &mut self,
        side: Side,
        task: &LoadedTask,
        variant: &Variant,
        view: &ViewSpec,
        output: Output,
    ) -> Result<Rendered, Vec<String>> {
        let (_, side) = self.adapter(side);
        let key = render_key(side, task, variant, view, output);
        if let Some(hit) = self.cache.get(&key) {
            return hit.clone();
        }
        let result = self.render_uncached(side, task, variant, view, output);
        self.cache.insert(key, result.clone());
        result
    }

    fn render_uncached(
        &mut self,
        side: Side,
        task: &LoadedTask,
        variant: &Variant,
        view: &ViewSpec,
        output: Output,
    ) -> Result<Rendered, Vec<String>> {
        let t = &task.task;
        let gpu = self.adapter(side).0.clone();
        let (scene_path, scene) = task.scene_of(view);
        let (renderer, loaded) = match self.renderers.entry((scene_path.to_owned(), side)) {
            std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::hash_map::Entry::Vacant(slot) => {
                let renderer =
                    Renderer::new(&gpu, scene.clone(), &self.root.join("assets")).map_err(|e| vec![e.to_string()])?;
                slot.insert((renderer, None))
            }
        };
        if *loaded != Some(variant.key) {
            *loaded = None;
            renderer.set_shaders(&variant.set).map_err(|d| d.iter().map(ToString::to_string).collect::<Vec<_>>())?;
            *loaded = Some(variant.key);
        }
        let scene = renderer.scene().clone();
        let mut request = RenderRequest::new(&scene, t.size[0], t.size[1], view.time);
        request.view = output.view();
        request.pcf = Some(t.pcf);
        request.camera =
            view.camera.as_ref().map(|p| Camera { position: p.position, target: p.target, ..scene.camera.clone() });
        let frame = renderer.render(&request).map_err(|e| vec![e.to_string()])?;
        Ok(Rendered { image: frame.image.to_rgba8(), millis: frame.timings.frame().as_secs_f64() * 1e3 })
    }
}

/// What identifies a render: the adapter, the shaders' text, the scene, the view, the output.
fn render_key(side: Side, task: &LoadedTask, variant: &Variant, view: &ViewSpec, output: Output) -> u64 {
    let t = &task.task;
    let mut h = DefaultHasher::new();
    (side, variant.key, task.scene_of(view).0, view.name.as_str(), view.time.to_bits(), output, t.size, t.pcf)
        .hash(&mut h);
    if let Some(pose) = &view.camera {
        pose.position.map(f64::to_bits).hash(&mut h);
        pose.target.map(f64::to_bits).hash(&mut h);
    }
    h.finish()
}

fn feedback(
    task: &LoadedTask,
    output: Output,
    reference: &Rendered,
    student: &Rendered,
    comparison: &Comparison,
) -> Option<String> {
    if output == Output::ShadowTerm {
        let clear = task.scene.clear_color.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        let dont_care = shadelab_render::passes::lit::DONT_CARE.map(|c| (c * 255.0).round() as u8);
        if let Some(text) = ShadowRegions::new(&reference.image, &student.image, &[clear, dont_care]).describe() {
            return Some(text);
        }
    }
    metric::describe_difference(&comparison.errors, reference.image.width(), task.task.threshold(output).pixel_flip)
}

/// A file-name-safe form of a task or view name: letters, digits and dashes only, so nothing
/// a manifest says can point a write outside the output folder.
pub fn slug(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_owned()
}

fn write_images(
    dir: &Path,
    task: &str,
    view: &str,
    output: Output,
    student: &image::RgbaImage,
    reference: &image::RgbaImage,
    diff: &image::RgbImage,
) -> Result<[String; 3], String> {
    let folder = dir.join(slug(task));
    std::fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let base = format!("{}-{}", slug(view), output.name().replace('_', "-"));
    let paths = ["student", "reference", "diff"].map(|kind| folder.join(format!("{base}-{kind}.png")));
    student.save(&paths[0]).map_err(|e| e.to_string())?;
    reference.save(&paths[1]).map_err(|e| e.to_string())?;
    diff.save(&paths[2]).map_err(|e| e.to_string())?;
    Ok(paths.map(|p| p.display().to_string()))
}

fn join(diagnostics: &[shadelab_render::shader::Diagnostic]) -> String {
    diagnostics.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")
}
