//! Grading one submission: every task's functions swapped into the reference (so other tasks'
//! mistakes cannot fail it), rendered from each of the task's views, and compared with the
//! reference's renders in the unit of what the task computes (see [`crate::metric`]).

use crate::cache::{self, ContentKey, KeyHasher, Recent, RenderCache, RenderResult, Rendered};
use crate::check::{self, ViewCheck};
use crate::class;
use crate::manifest::{LoadedTask, Output, load_tasks};
use crate::metric::Scores;
use crate::mutation::Mutation;
use crate::reference::Reference;
use crate::report::{Diagnosis, Report, TaskReport, ViewReport};
use crate::submission::Submission;
use shadelab_render::shader::{Diagnostic, NamedText, ShaderSet, SpliceError};
use shadelab_render::{FloatImage, Gpu, Lab, RenderError, RenderRequest, Renderers, Scene};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    #[error(transparent)]
    Manifest(#[from] crate::manifest::ManifestError),
    #[error(transparent)]
    Mutations(#[from] crate::mutation::MutationError),
    #[error(transparent)]
    NoReference(#[from] crate::reference::ReferenceError),
    /// The reference WGSL does not load.
    #[error("reference: {}", join(.0))]
    Reference(Vec<Diagnostic>),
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
    /// Do not render the student's whole code together (`combined` in the report), which no
    /// verdict depends on: for tools that read verdicts only.
    pub skip_combined: bool,
}

/// A shader set with a key of its content: its files and the framework files composed with
/// them.
#[derive(Clone)]
struct Variant {
    set: ShaderSet,
    key: ContentKey,
}

impl Variant {
    fn new(set: ShaderSet, lab: Lab) -> Self {
        let mut h = KeyHasher::new("variant");
        h.str(&set.lab);
        for f in set.files().iter().chain(&lab.framework_files()) {
            h.str(&f.path.to_string_lossy());
            h.str(&f.text);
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

/// Which renderer draws a variant. Each keeps its shaders loaded, so that grading a view does
/// not recompile the reference, the student's task and the student's whole lab in turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Lane {
    /// The reference and the known mistakes.
    Reference,
    /// The task's functions in the reference: the verdict.
    Isolated,
    /// The student's whole lab.
    Combined,
}

impl Lane {
    fn side(self) -> Side {
        match self {
            Lane::Reference => Side::Reference,
            Lane::Isolated | Lane::Combined => Side::Student,
        }
    }
}

/// One render a view needs: a scene of [`ViewCheck::scenes`] with its content key, and the
/// request.
struct Shot {
    scene: Scene,
    scene_key: ContentKey,
    request: RenderRequest,
}

/// A view's renders, before they are compared.
struct Drawn<'a> {
    check: ViewCheck<'a>,
    /// The reference's, in the order of [`ViewCheck::scenes`].
    references: Vec<Rendered>,
    /// The task's functions in the reference.
    student: Rendered,
    /// The student's whole lab, unless the grader skips it or it does not render.
    combined: Option<Combined>,
}

/// The whole lab's render of a view, to be compared (with the key its scores are kept under),
/// or its scores, kept from another task's view of the same picture.
enum Combined {
    Drawn(ContentKey, Rendered),
    Judged(Scores),
}

pub struct Grader {
    /// The student's renders, and every other one without a reference adapter. Keyed by scene
    /// content and lane; each renderer keeps the variant it last drew loaded.
    renderers: Renderers<(ContentKey, Lane)>,
    /// Renders the reference and the known mistakes when they should come from another
    /// adapter than the student's renders: how verdicts are shown to hold across backends.
    reference_renderers: Option<Renderers<(ContentKey, Lane)>>,
    root: PathBuf,
    tasks: Vec<LoadedTask>,
    mutations: HashMap<String, Vec<Mutation>>,
    references: HashMap<Lab, Variant>,
    /// Reference and known-mistake renders: made once per run (or per class, on disk),
    /// however many submissions.
    cache: RenderCache,
    /// Where `cache` keeps its renders on disk, if anywhere.
    cache_dir: Option<PathBuf>,
    /// What is kept for later: how many renderers and renders in memory.
    keep: Keep,
    /// Content keys of asset files, read once.
    assets: HashMap<PathBuf, ContentKey>,
    /// The student's renders (each task's functions in the reference, and the whole lab) most
    /// recently asked for: the tasks of a lab share many views, for which the whole lab draws
    /// the same picture.
    students: Recent<Rendered>,
    /// The whole lab's scores against a view's references, recently compared: a lab's tasks
    /// share views, and the whole lab's picture of a view is the same for each.
    combined_scores: Recent<Scores>,
}

/// How much of what it made a grader keeps for later.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Keep {
    /// Everything a next submission needs again: every scene's renderers with their compiled
    /// shaders, and every render of the reference and of the known mistakes. For a grader that
    /// grades one submission after another (batch mode's processes, the measuring tools).
    #[default]
    EverySubmission,
    /// What the rest of one submission's tasks use again: for a process that grades one upload
    /// in a container with little memory (Gradescope's default is 768 MB). The tasks are graded
    /// lab by lab, so the renderers of scenes no later task draws (a renderer holds its
    /// targets, shadow map and pipelines: 10 to 20 MB on lavapipe) and renders no later task
    /// compares with are let go. Grading the handout then peaks at about half the memory.
    OneSubmission,
}

impl Keep {
    /// How many renderers are kept: a task's views draw at most three scenes, each in three
    /// lanes, so grading one task never makes one again.
    fn renderers(self) -> usize {
        match self {
            Keep::EverySubmission => usize::MAX,
            Keep::OneSubmission => 9,
        }
    }

    /// How many of the student's renders are kept: for one submission, more than the views one
    /// task has (11 at most), so that the next task of the lab finds the whole lab's renders of
    /// the views they share (about 19 MB at the tasks' size); for a class, more than a lab's
    /// public views (the shadow lab's: 35), as students who wrote the same function share its
    /// renders and a check after a save finds every unchanged task's (about 50 MB).
    fn student_renders(self) -> usize {
        match self {
            Keep::EverySubmission => 64,
            Keep::OneSubmission => 24,
        }
    }

    /// How many reference and known-mistake renders are kept in memory: more than grading one
    /// task asks for (its views' references and its known mistakes' renders; the handout's
    /// shadow-2.1 asks for the most, 84), so that the tasks of a lab, which share views, find
    /// them again: about 75 MB at the tasks' size. One pushed out is drawn again or read from
    /// the disk cache.
    fn renders(self) -> usize {
        match self {
            Keep::EverySubmission => usize::MAX,
            Keep::OneSubmission => 96,
        }
    }
}

/// How many of the whole lab's comparisons a grader keeps: a submission's (at most one per
/// view of every task), a few bytes each.
const COMBINED_SCORES_KEPT: usize = 512;

impl Grader {
    /// Loads the tasks under `root/tasks`, the reference (a checkout's `solutions/` or a
    /// bundle's pack, see [`Reference`]), the assets under `root/assets`.
    pub fn new(gpu: &Gpu, root: &Path) -> Result<Self, SetupError> {
        let tasks = load_tasks(&root.join("tasks"))?;
        let reference = Reference::open(root)?;
        let mut mutations = HashMap::new();
        let mut references = HashMap::new();
        for t in &tasks {
            mutations.insert(t.task.id.clone(), reference.mutations(&t.task.id)?);
            let lab = t.lab();
            if let std::collections::hash_map::Entry::Vacant(slot) = references.entry(lab) {
                let set = reference.lab(lab).map_err(SetupError::Reference)?;
                slot.insert(Variant::new(set, lab));
            }
        }
        let keep = Keep::default();
        Ok(Self {
            renderers: Renderers::new(gpu, root.join("assets")).keeping(keep.renderers()),
            reference_renderers: None,
            root: root.to_owned(),
            tasks,
            mutations,
            references,
            cache: RenderCache::new(keep.renders(), None),
            cache_dir: None,
            keep,
            assets: HashMap::new(),
            students: Recent::new(keep.student_renders()),
            combined_scores: Recent::new(COMBINED_SCORES_KEPT),
        })
    }

    /// Keeps reference and known-mistake renders in `dir` across runs.
    pub fn with_cache_dir(mut self, dir: PathBuf) -> Self {
        self.cache_dir = Some(dir);
        self.cache = RenderCache::new(self.keep.renders(), self.cache_dir.clone());
        self
    }

    /// Keeps what `keep` says for later.
    pub fn with_keep(mut self, keep: Keep) -> Self {
        self.keep = keep;
        self.renderers = self.renderers_on(&self.renderers.gpu().clone());
        self.reference_renderers = self.reference_renderers.as_ref().map(|r| self.renderers_on(&r.gpu().clone()));
        self.cache = RenderCache::new(keep.renders(), self.cache_dir.clone());
        self.students = Recent::new(keep.student_renders());
        self
    }

    /// Renderers on `gpu` for the grader's assets, as many kept as `keep` says.
    fn renderers_on(&self, gpu: &Gpu) -> Renderers<(ContentKey, Lane)> {
        Renderers::new(gpu, self.root.join("assets")).keeping(self.keep.renderers())
    }

    /// Renders the reference and the known mistakes on `gpu`, the student's code on the
    /// grader's own adapter.
    pub fn with_reference_gpu(mut self, gpu: &Gpu) -> Self {
        self.reference_renderers = Some(self.renderers_on(gpu));
        self
    }

    /// Makes new devices for lost ones, so that the next task (and submission) carries on.
    /// Returns why a device was lost, if one was. Renders that failed with it are forgotten;
    /// finished ones stay valid.
    fn replace_lost_devices(&mut self) -> Option<String> {
        let mut why = None;
        let (assets, kept) = (self.root.join("assets"), self.keep.renderers());
        for renderers in std::iter::once(&mut self.renderers).chain(self.reference_renderers.as_mut()) {
            let Some(reason) = renderers.gpu().lost() else { continue };
            let gpu = renderers.gpu().recreate().unwrap_or_else(|e| {
                log::error!("cannot re-create the lost device: {e}");
                renderers.gpu().clone()
            });
            *renderers = Renderers::new(&gpu, assets.clone()).keeping(kept);
            why = Some(reason);
        }
        if why.is_some() {
            self.cache.forget_failures();
        }
        why
    }

    /// The adapter of `side`: the grader's own, or the reference adapter for the reference's
    /// side when one was given.
    fn adapter(&self, side: Side) -> &Gpu {
        match (&self.reference_renderers, side) {
            (Some(renderers), Side::Reference) => renderers.gpu(),
            _ => self.renderers.gpu(),
        }
    }

    /// The adapter the submissions render on.
    pub fn adapter_summary(&self) -> String {
        self.renderers.gpu().summary().to_string()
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
        let reports = tasks.iter().map(|task| self.grade_task(task, submission, options)).collect();
        let mut adapter = self.renderers.gpu().summary().to_string();
        if let Some(reference) = self.reference_renderers.as_ref().map(Renderers::gpu) {
            adapter = format!("{adapter}; reference on {}", reference.summary());
        }
        Report {
            schema_version: Report::SCHEMA_VERSION,
            submission: submission.root().display().to_string(),
            adapter,
            tasks: reports,
        }
    }

    /// Grades one task, which may be one of [`Grader::tasks`] with views added (the variant
    /// generator probes with more views than a task has).
    pub fn grade_task(&mut self, task: &LoadedTask, submission: &Submission, options: &GradeOptions) -> TaskReport {
        let mut report = self.grade_task_on_device(task, submission, options);
        if let Some(why) = self.replace_lost_devices() {
            report.passed = false;
            report.score = 0.0;
            report.error = Some(format!("the graphics device was lost while this task was graded ({why})"));
        }
        report
    }

    fn grade_task_on_device(
        &mut self,
        task: &LoadedTask,
        submission: &Submission,
        options: &GradeOptions,
    ) -> TaskReport {
        let t = &task.task;
        let mut report = TaskReport::new(t);
        let lab = task.lab();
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
        let (combined, errors) = match lab.check(&student) {
            Ok(_) => ((!options.skip_combined).then(|| Variant::new(student.clone(), lab)), Vec::new()),
            Err(diagnostics) => {
                report.diagnostics = diagnostics.iter().map(ToString::to_string).collect();
                report.compile_errors = class::compile_errors(&student, &diagnostics, &self.tasks);
                (None, diagnostics)
            }
        };
        report.code = class::task_code(task, &student, &self.references[&lab].set);
        if let Some(why) = check::refused_by_compiler(task, &student, &errors) {
            report.error = Some(why);
            return report;
        }
        let isolated = match self.isolate(lab, &student, task) {
            Ok(v) => v,
            Err(e) => {
                report.error = Some(e.to_string());
                return report;
            }
        };

        let reference_variant = self.references[&lab].clone();
        // First every render the task's views need, then their comparisons, which are the
        // CPU's alone and run on every core at once.
        let mut drawn = Vec::new();
        for check in task.checks(options.hidden) {
            let shots = self.shots(&check);
            let mut references = Vec::new();
            for shot in &shots {
                match self.reference_render(&reference_variant, shot) {
                    Ok(r) => references.push(r),
                    Err(e) => {
                        report.error = Some(format!("the reference does not render: {}", e.join("; ")));
                        return report;
                    }
                }
            }
            let nominal = &shots[0];
            let student = match self.student_render(Lane::Isolated, &isolated, nominal) {
                Ok(r) => r,
                Err(e) => {
                    report.error = Some("the task's functions do not compile together with the reference".into());
                    if report.diagnostics.is_empty() {
                        report.diagnostics = e;
                    }
                    return report;
                }
            };
            // The whole lab draws one picture for the views several tasks share, and its
            // comparison with a view's references is made once too.
            let combined = combined.as_ref().and_then(|c| {
                let mut h = KeyHasher::new("combined comparison");
                h.key(render_key(self.adapter(Side::Student), c, nominal));
                for shot in &shots {
                    h.key(render_key(self.adapter(Side::Reference), &reference_variant, shot));
                }
                h.str(&format!("{:?} {:?} {:?}", check.output, check.tolerance, check.background));
                let key = h.finish();
                match self.combined_scores.get(key) {
                    Some(scores) => Some(Combined::Judged(scores)),
                    None => self.student_render(Lane::Combined, c, nominal).ok().map(|r| Combined::Drawn(key, r)),
                }
            });
            drawn.push(Drawn { check, references, student, combined });
        }
        let judged = on_every_core(&drawn, |d| {
            let references: Vec<&FloatImage> = d.references.iter().map(|r| &r.image).collect();
            let judged = d.check.judge(&references, &d.student.image);
            let combined = match &d.combined {
                Some(Combined::Drawn(_, r)) => Some(d.check.judge(&references, &r.image).comparison.scores),
                Some(Combined::Judged(scores)) => Some(scores.clone()),
                None => None,
            };
            let images = options.out.as_ref().and_then(|dir| {
                let pictures = [&d.student.image, references[0]].map(|i| display(d.check.output, i));
                let heat_map = judged.comparison.heat_map();
                write_images(dir, &t.id, &d.check.view.name, d.check.output, &pictures, &heat_map)
                    .map_err(|e| log::error!("cannot write images: {e}"))
                    .ok()
            });
            (judged, combined, images)
        });
        let mut student_renders = Vec::new();
        for (d, (judged, combined, images)) in drawn.into_iter().zip(judged) {
            if let (Some(Combined::Drawn(key, _)), Some(scores)) = (&d.combined, &combined) {
                self.combined_scores.insert(*key, scores.clone());
            }
            report.views.push(ViewReport {
                view: d.check.view.name.clone(),
                hidden: d.check.hidden,
                output: d.check.output.name().to_owned(),
                isolated: judged.comparison.scores,
                combined,
                student_ms: d.student.millis,
                reference_ms: d.references[0].millis,
                feedback: judged.feedback,
                images,
            });
            student_renders.push((d.check, d.student));
        }
        report.tally();
        if !report.passed && !options.skip_hints {
            report.diagnosis = self.diagnose(lab, task, &student_renders);
        }
        report
    }

    /// The renders of `check`'s scenes, each with its content key.
    fn shots(&mut self, check: &ViewCheck) -> Vec<Shot> {
        check
            .scenes
            .iter()
            .map(|scene| Shot { scene: scene.clone(), scene_key: self.scene_key(scene), request: check.request(scene) })
            .collect()
    }

    /// What determines a scene's pictures: its description and every asset file it reads.
    fn scene_key(&mut self, scene: &Scene) -> ContentKey {
        let mut h = KeyHasher::new("scene");
        h.bytes(&serde_json::to_vec(scene).expect("a scene serialises"));
        for file in scene.asset_files() {
            let key = *self
                .assets
                .entry(file.clone())
                .or_insert_with(|| cache::file_key(&self.root.join("assets").join(&file)));
            h.str(&file.to_string_lossy());
            h.key(key);
        }
        h.finish()
    }

    /// The reference with the task's functions taken from the student's files.
    fn isolate(&self, lab: Lab, student: &ShaderSet, task: &LoadedTask) -> Result<Variant, SpliceError> {
        Ok(Variant::new(check::isolate(&self.references[&lab].set, task, student)?, lab))
    }

    /// What the student's renders say about the mistake ([`check::diagnosis`]), from the
    /// known mistakes that give the same renders in every view.
    fn diagnose(&mut self, lab: Lab, task: &LoadedTask, student: &[(ViewCheck, Rendered)]) -> Option<Diagnosis> {
        let mutations = self.mutations(&task.task.id).to_vec();
        let mut candidates = Vec::new();
        for (hint, text) in check::mistakes(&mutations) {
            let file = [NamedText { name: &task.task.file, text }];
            let Ok(set) = check::splice(&self.references[&lab].set, lab, task, &file, None) else {
                continue;
            };
            let variant = Variant::new(set, lab);
            let order = check::trial_order(student.iter().map(|(check, _)| check.output));
            let matches = order.into_iter().all(|i| {
                let (check, rendered) = &student[i];
                let shot = self.shots(check).swap_remove(0);
                self.reference_render(&variant, &shot).is_ok_and(|m| check.reproduces(&m.image, &rendered.image))
            });
            if matches {
                candidates.push(hint.to_owned());
            }
        }
        let pictures: Vec<(&ViewCheck, &FloatImage)> = student.iter().map(|(c, r)| (c, &r.image)).collect();
        check::diagnosis(task, &pictures, candidates)
    }

    /// A render of the reference or of a known mistake, which every submission of a class
    /// needs: kept in memory for the grader's life and, when it has a cache folder, on disk.
    /// Student renders are not kept: each is needed once, and a long session (the workbench
    /// grading after every save, the variant generator) would otherwise grow without bound.
    fn reference_render(&mut self, variant: &Variant, shot: &Shot) -> RenderResult {
        let key = render_key(self.adapter(Side::Reference), variant, shot);
        if let Some(hit) = self.cache.get(key) {
            return hit;
        }
        let result = self.render(Lane::Reference, variant, shot);
        self.cache.insert(key, result.clone());
        result
    }

    /// A render of the student's code (`lane` is the isolated or the combined one), drawn
    /// unless it is among the recent ones kept.
    fn student_render(&mut self, lane: Lane, variant: &Variant, shot: &Shot) -> RenderResult {
        let key = render_key(self.adapter(Side::Student), variant, shot);
        if let Some(hit) = self.students.get(key) {
            return Ok(hit);
        }
        let rendered = self.render(lane, variant, shot)?;
        self.students.insert(key, rendered.clone());
        Ok(rendered)
    }

    /// Renders `variant` for one shot with `lane`'s renderer of the shot's scene.
    fn render(&mut self, lane: Lane, variant: &Variant, shot: &Shot) -> RenderResult {
        let renderers = match (&mut self.reference_renderers, lane.side()) {
            (Some(renderers), Side::Reference) => renderers,
            _ => &mut self.renderers,
        };
        let renderer = renderers
            .get((shot.scene_key, lane), || Ok::<_, RenderError>(shot.scene.clone()))
            .map_err(|e| vec![e.to_string()])?;
        renderer.set_shaders(&variant.set).map_err(|d| d.iter().map(ToString::to_string).collect::<Vec<_>>())?;
        let frame = renderer.render(&shot.request).map_err(|e| vec![e.to_string()])?;
        Ok(Rendered { image: frame.image, millis: frame.timings.frame().as_secs_f64() * 1e3 })
    }
}

/// What identifies a render: the renderer, the adapter, the shaders' text, the scene's content,
/// the request.
fn render_key(gpu: &Gpu, variant: &Variant, shot: &Shot) -> ContentKey {
    let mut h = KeyHasher::new("render");
    h.str(shadelab_render::FINGERPRINT);
    h.str(&gpu.summary().to_string());
    h.key(variant.key);
    h.key(shot.scene_key);
    h.str(&format!("{:?}", shot.request));
    h.finish()
}

/// `f` of every item, the items shared out among the machine's cores.
fn on_every_core<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let mut results: Vec<Option<R>> = items.iter().map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else { return done };
                        done.push((i, f(item)));
                    }
                })
            })
            .collect();
        for worker in workers {
            match worker.join() {
                Ok(done) => done.into_iter().for_each(|(i, r)| results[i] = Some(r)),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    results.into_iter().map(|r| r.expect("every item was taken by a worker")).collect()
}

/// A render as a picture for people: directions as colours (x, y, z from -1..1 to 0..1).
fn display(output: Output, image: &FloatImage) -> image::RgbaImage {
    match output {
        Output::Direction => {
            let pixels = image.pixels.iter().map(|p| [p[0] * 0.5 + 0.5, p[1] * 0.5 + 0.5, p[2] * 0.5 + 0.5, 1.0]);
            FloatImage { width: image.width, height: image.height, pixels: pixels.collect() }.to_rgba8()
        }
        _ => image.to_rgba8(),
    }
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
    [student, reference]: &[image::RgbaImage; 2],
    diff: &image::RgbImage,
) -> Result<[String; 3], image::ImageError> {
    let folder = dir.join(slug(task));
    std::fs::create_dir_all(&folder)?;
    let base = format!("{}-{}", slug(view), output.name().replace('_', "-"));
    let paths = ["student", "reference", "diff"].map(|kind| folder.join(format!("{base}-{kind}.png")));
    student.save(&paths[0])?;
    reference.save(&paths[1])?;
    diff.save(&paths[2])?;
    Ok(paths.map(|p| p.display().to_string()))
}

fn join(diagnostics: &[Diagnostic]) -> String {
    diagnostics.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")
}

#[cfg(test)]
mod tests {
    use super::on_every_core;

    #[test]
    fn work_shared_among_cores_comes_back_in_the_items_order() {
        let items: Vec<u64> = (0..1000).collect();
        // Uneven work, so that workers finish out of order.
        let squares = on_every_core(&items, |&i| {
            std::thread::sleep(std::time::Duration::from_micros(i % 7 * 50));
            i * i
        });
        assert_eq!(squares, items.iter().map(|i| i * i).collect::<Vec<_>>());
        assert!(on_every_core(&[] as &[u64], |&i| i).is_empty());
    }
}
