//! The workbench's checks, for an event loop that must not wait on the GPU: a lab's tasks
//! (the live verdicts after each compile) or one task (Check) judged on their public views by
//! the grader's own rules ([`check`]): each task's functions put into the reference, rendered
//! from each view, and compared with the reference's renders in the task's unit and tolerance.
//!
//! A check is queued a few tasks a frame (each task's pictures drawn and their copies back
//! started) and judged once every copy has arrived, a few tasks a frame too, asked each frame
//! ([`Checker::poll`]), so that a browser's page keeps answering meanwhile; a thread that may wait
//! polls the device in between. The reference's pictures never change, so each is read back
//! once per checker.
//!
//! A task checked alone that fails then gets the grader's hint: the task's known mistakes,
//! from the reference's pack, are rendered from the same views and the one that gives the
//! student's pictures is named. Their pictures never change either, and are kept too.

use crate::check::{self, ViewCheck};
use crate::manifest::LoadedTask;
use crate::reference::Reference as Pack;
use crate::report::{Diagnosis, TaskReport, ViewReport};
use shadelab_render::assets::{Assets, MemoryAssets};
use shadelab_render::shader::{Diagnostic, NamedText, ShaderSet};
use shadelab_render::target::PendingImage;
use shadelab_render::{FloatImage, Gpu, Lab, RenderError, RenderRequest, Renderers, Scene};
use std::collections::HashMap;

/// Whose code a renderer draws: the reference's, or one task's functions in it (a renderer
/// each, so a task whose functions did not change is not compiled again).
#[derive(Clone, PartialEq, Eq, Hash)]
enum Role {
    Reference,
    Task(String),
    /// One task's known mistakes, one after another.
    Mistakes(String),
}

/// What checks the open lab: its tasks, the reference, and the renderers and reference
/// pictures kept between checks.
pub struct Checker<A = MemoryAssets> {
    gpu: Gpu,
    tasks: Vec<LoadedTask>,
    reference: ShaderSet,
    /// By the scene's JSON and the role.
    renderers: Renderers<(String, Role), A>,
    /// The reference's pictures: by [`PictureKey`].
    references: HashMap<PictureKey, FloatImage>,
    /// Each task's known mistakes: the hint, and the text of the task's file.
    mistakes: HashMap<String, Vec<(String, String)>>,
    /// The known mistakes' pictures: by task, check and mistake.
    mistake_pictures: HashMap<PictureKey, FloatImage>,
    /// The student's pictures of the tasks that failed the last check, by task and check, until
    /// the task's hint is looked for.
    failed: HashMap<String, Vec<(usize, FloatImage)>>,
}

/// A kept picture's place: the task, the check's index in [`LoadedTask::checks`], and the
/// scene's in [`ViewCheck::scenes`] (for the reference) or the mistake's (for a mistake).
type PictureKey = (String, usize, usize);

/// A picture of the reference or of a known mistake that a check waits for, or one kept from
/// an earlier check.
enum Picture {
    Pending(PendingImage),
    Kept,
}

impl Picture {
    fn ready(&self, gpu: &Gpu) -> bool {
        match self {
            Picture::Pending(p) => p.is_ready(gpu),
            Picture::Kept => true,
        }
    }

    /// Keeps an arrived picture under `key`.
    fn keep(self, kept: &mut HashMap<PictureKey, FloatImage>, key: PictureKey) -> Result<(), String> {
        if let Picture::Pending(p) = self {
            kept.insert(key, p.take().map_err(|e| e.to_string())?);
        }
        Ok(())
    }
}

/// One task of a check under way: its report so far (an error ends it early), and per check
/// of [`LoadedTask::checks`] the reference's pictures and the student's.
struct TaskRun {
    report: TaskReport,
    views: Vec<(usize, Vec<Picture>, PendingImage)>,
}

/// What a check judges.
#[derive(Clone, Copy, Debug)]
pub enum Scope<'a> {
    /// Every task of the lab, without hints (the live verdicts).
    Lab,
    /// One task, with its hint when it fails (Check).
    Task(&'a str),
}

/// A check under way: the tasks started, and the student's files for those still to start;
/// then, for a task checked alone that failed, its hint being looked for.
pub struct Run {
    student: ShaderSet,
    /// The compiler's errors in the student's lab as they wrote it (see
    /// [`check::refused_by_compiler`]).
    errors: Vec<Diagnostic>,
    /// The task checked, or every task of the lab.
    only: Option<String>,
    /// The tasks started and not yet judged, in the order of the checker's tasks.
    tasks: Vec<TaskRun>,
    /// The reports of the tasks judged so far, in the same order (before [`Run::tasks`]).
    judged: Vec<TaskReport>,
    diagnosing: Option<(TaskReport, Diagnosing)>,
}

/// How long one frame may spend starting tasks or judging them: compiling a task's renderer
/// and queueing its pictures takes a few hundred milliseconds on a CPU device, and so does
/// judging a task's pictures in a browser (FLIP of each final image: the shadow lab's seven
/// tasks took 681 ms in one frame of the page on SwiftShader, 2 cores), and the page should
/// keep answering the pointer and the keys meanwhile.
const FRAME_BUDGET: web_time::Duration = web_time::Duration::from_millis(40);

impl<A: Assets> Checker<A> {
    /// The checker of the tasks among `tasks` of the lab whose reference code is `reference`
    /// (which the caller has read from `pack` for its own pictures too), the known mistakes
    /// from `pack`.
    pub fn new(gpu: &Gpu, assets: A, tasks: &[LoadedTask], reference: ShaderSet, pack: &Pack) -> Self {
        let tasks: Vec<LoadedTask> = tasks.iter().filter(|t| t.lab().name() == reference.lab).cloned().collect();
        let mistakes = tasks
            .iter()
            .map(|t| {
                let mutations = pack.mutations(&t.task.id).unwrap_or_else(|e| {
                    log::warn!("the known mistakes of {} cannot be read: {e}", t.task.id);
                    Vec::new()
                });
                let wrong =
                    check::mistakes(&mutations).into_iter().map(|(h, t)| (h.to_owned(), t.to_owned())).collect();
                (t.task.id.clone(), wrong)
            })
            .collect();
        Self {
            gpu: gpu.clone(),
            tasks,
            reference,
            renderers: Renderers::new(gpu, assets),
            references: HashMap::new(),
            mistakes,
            mistake_pictures: HashMap::new(),
            failed: HashMap::new(),
        }
    }

    /// A check of `student` (the lab's files as the student has them) in `scope`:
    /// [`Checker::poll`] queues its pictures a few tasks a frame, then, once they have all
    /// arrived, judges them a few tasks a frame too.
    pub fn start(&mut self, student: &ShaderSet, scope: Scope) -> Run {
        let only = match scope {
            Scope::Lab => None,
            Scope::Task(id) => Some(id.to_owned()),
        };
        let errors = Lab::from_name(&student.lab).ok().and_then(|lab| lab.check(student).err()).unwrap_or_default();
        Run { student: student.clone(), errors, only, tasks: Vec::new(), judged: Vec::new(), diagnosing: None }
    }

    /// Starts the run's next tasks, for up to [`FRAME_BUDGET`] (one task at least); whether
    /// every task has started.
    fn start_tasks(&mut self, run: &mut Run) -> bool {
        let started = web_time::Instant::now();
        let tasks = std::mem::take(&mut self.tasks);
        let chosen: Vec<&LoadedTask> = tasks.iter().filter(|t| run.checks(t)).collect();
        while let Some(task) = chosen.get(run.judged.len() + run.tasks.len()) {
            let next = self.start_task(task, &run.student, &run.errors);
            run.tasks.push(next);
            if started.elapsed() >= FRAME_BUDGET {
                break;
            }
        }
        let all = run.judged.len() + run.tasks.len() == chosen.len();
        self.tasks = tasks;
        all
    }

    fn start_task(&mut self, task: &LoadedTask, student: &ShaderSet, errors: &[Diagnostic]) -> TaskRun {
        let mut run = TaskRun { report: TaskReport::new(&task.task), views: Vec::new() };
        if let Some(why) = check::refused_by_compiler(task, student, errors) {
            run.report.error = Some(why);
            return run;
        }
        let isolated = match check::isolate(&self.reference, task, student) {
            Ok(set) => set,
            Err(e) => {
                run.report.error = Some(e.to_string());
                return run;
            }
        };
        let id = &task.task.id;
        let reference = self.reference.clone();
        for (i, view) in task.checks(false).iter().enumerate() {
            let mut references = Vec::new();
            for (s, scene) in view.scenes.iter().enumerate() {
                let picture = match self.references.contains_key(&(id.clone(), i, s)) {
                    true => Ok(Picture::Kept),
                    false => {
                        self.render(scene, Role::Reference, &reference, &view.request(scene)).map(Picture::Pending)
                    }
                };
                match picture {
                    Ok(p) => references.push(p),
                    Err(e) => {
                        run.report.error = Some(format!("the reference does not render: {e}"));
                        return run;
                    }
                }
            }
            match self.render(view.scene(), Role::Task(id.clone()), &isolated, &view.request(view.scene())) {
                Ok(student) => run.views.push((i, references, student)),
                Err(e) => {
                    run.report.error = Some("the task's functions do not compile together with the reference".into());
                    run.report.diagnostics = vec![e];
                    return run;
                }
            }
        }
        run
    }

    /// Draws `request` of `scene` with `shaders` on the renderer of `role`, and starts its
    /// copy back.
    fn render(
        &mut self,
        scene: &Scene,
        role: Role,
        shaders: &ShaderSet,
        request: &RenderRequest,
    ) -> Result<PendingImage, String> {
        let key = (serde_json::to_string(scene).map_err(|e| e.to_string())?, role);
        let renderer = self.renderers.get(key, || Ok::<_, RenderError>(scene.clone())).map_err(|e| e.to_string())?;
        renderer.set_shaders(shaders).map_err(|d| d.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))?;
        renderer.render_later(request).map_err(|e| e.to_string())
    }

    /// The check's reports once every picture has arrived (the reference's are kept for the
    /// next check), with the hint of a task checked alone that failed; `None` while some are
    /// on their way. A task the lab does not have gets no report.
    pub fn poll(&mut self, run: &mut Run) -> Option<Vec<TaskReport>> {
        if let Some((_, diagnosing)) = &mut run.diagnosing {
            let diagnosis = self.poll_diagnosis(diagnosing)?;
            let (mut report, _) = run.diagnosing.take().expect("matched above");
            report.diagnosis = diagnosis;
            return Some(vec![report]);
        }
        let mut reports = self.judge_all(run)?;
        if run.only.is_some()
            && let [report] = reports.as_slice()
            && let Some(diagnosing) = self.diagnose(&report.id)
        {
            run.diagnosing = Some((reports.remove(0), diagnosing));
            return None;
        }
        Some(reports)
    }

    fn judge_all(&mut self, run: &mut Run) -> Option<Vec<TaskReport>> {
        if !self.start_tasks(run) {
            return None;
        }
        if !run.tasks.iter().all(|t| t.arrived(&self.gpu)) {
            return None;
        }
        // Judged a few tasks a frame, as they are started (one at least a frame).
        let started = web_time::Instant::now();
        let tasks = std::mem::take(&mut self.tasks);
        let chosen: Vec<&LoadedTask> = tasks.iter().filter(|t| run.checks(t)).collect();
        while let Some(task) = chosen.get(run.judged.len())
            && !run.tasks.is_empty()
        {
            let report = self.judge(task, run.tasks.remove(0));
            run.judged.push(report);
            if started.elapsed() >= FRAME_BUDGET {
                break;
            }
        }
        self.tasks = tasks;
        run.tasks.is_empty().then(|| std::mem::take(&mut run.judged))
    }

    fn judge(&mut self, task: &LoadedTask, run: TaskRun) -> TaskReport {
        let TaskRun { mut report, views } = run;
        let checks: Vec<ViewCheck> = task.checks(false);
        let mut pictures = Vec::new();
        for (i, references, student) in views {
            let key = |s| (task.task.id.clone(), i, s);
            let arrived = references
                .into_iter()
                .enumerate()
                .try_for_each(|(s, picture)| picture.keep(&mut self.references, key(s)));
            let student = match arrived.and_then(|()| student.take().map_err(|e| e.to_string())) {
                Ok(image) => image,
                Err(e) => {
                    report.error = Some(format!("a picture did not come back from the device: {e}"));
                    report.views.clear();
                    return report;
                }
            };
            let check = &checks[i];
            // Every one is there: kept from before, or inserted just now; none is ever removed.
            let references: Vec<&FloatImage> = (0..check.scenes.len()).map(|s| &self.references[&key(s)]).collect();
            let judged = check.judge(&references, &student);
            report.views.push(ViewReport {
                view: check.view.name.clone(),
                hidden: false,
                output: check.output.name().to_owned(),
                isolated: judged.comparison.scores,
                combined: None,
                student_ms: 0.0,
                reference_ms: 0.0,
                feedback: judged.feedback,
                images: None,
            });
            pictures.push((i, student));
        }
        self.failed.remove(&task.task.id);
        if report.error.is_none() {
            report.tally();
            if !report.passed {
                self.failed.insert(task.task.id.clone(), pictures);
            }
        }
        report
    }

    /// Tasks whose pictures have all arrived (those judged included), and tasks checked.
    pub fn progress(&self, run: &Run) -> (usize, usize) {
        let arrived = run.judged.len() + run.tasks.iter().filter(|t| t.arrived(&self.gpu)).count();
        (arrived, self.tasks.iter().filter(|t| run.checks(t)).count())
    }
}

/// The hint of a task that failed the last check, being looked for: per known mistake, its
/// pictures of the task's checks, or `None` when it does not build with the reference.
struct Diagnosing {
    task: String,
    mistakes: Vec<Option<Vec<(usize, Picture)>>>,
}

impl<A: Assets> Checker<A> {
    /// Starts looking for the hint of `task`, when it failed the last check and has not been
    /// looked for since; [`Checker::poll_diagnosis`] renders its known mistakes a few a frame
    /// and compares them with the student's pictures.
    fn diagnose(&self, task: &str) -> Option<Diagnosing> {
        self.failed.contains_key(task).then(|| Diagnosing { task: task.to_owned(), mistakes: Vec::new() })
    }

    /// The task's hint once every mistake's picture has arrived (`Some(None)` when nothing
    /// can be said); `None` while some are on their way.
    fn poll_diagnosis(&mut self, d: &mut Diagnosing) -> Option<Option<Diagnosis>> {
        let Some(task) = self.tasks.iter().position(|t| t.task.id == d.task) else { return Some(None) };
        let count = self.mistakes.get(&d.task).map_or(0, Vec::len);
        if d.mistakes.len() < count {
            let task = self.tasks[task].clone();
            let started = web_time::Instant::now();
            while d.mistakes.len() < count {
                let text = self.mistakes[&d.task][d.mistakes.len()].1.clone();
                let pictures = self.start_mistake(&task, d.mistakes.len(), &text);
                d.mistakes.push(pictures);
                if started.elapsed() >= FRAME_BUDGET {
                    return None;
                }
            }
        }
        let arrived = d.mistakes.iter().flatten().flatten().all(|(_, p)| p.ready(&self.gpu));
        if !arrived {
            return None;
        }
        let Some(student) = self.failed.remove(&d.task) else { return Some(None) };
        let task = &self.tasks[task];
        let checks = task.checks(false);
        let mut candidates = Vec::new();
        for (m, pictures) in std::mem::take(&mut d.mistakes).into_iter().enumerate() {
            let Some(pictures) = pictures else { continue };
            let key = |i| (d.task.clone(), i, m);
            let kept = pictures.into_iter().try_for_each(|(i, p)| p.keep(&mut self.mistake_pictures, key(i)));
            if let Err(e) = kept {
                log::warn!("a known mistake's picture did not come back from the device: {e}");
                continue;
            }
            let order = check::trial_order(student.iter().map(|(i, _)| checks[*i].output));
            let reproduced = order.into_iter().all(|k| {
                let (i, picture) = &student[k];
                // Kept above, or from an earlier look; none is ever removed.
                checks[*i].reproduces(&self.mistake_pictures[&key(*i)], picture)
            });
            if reproduced {
                candidates.push(self.mistakes[&d.task][m].0.clone());
            }
        }
        let pairs: Vec<(&ViewCheck, &FloatImage)> = student.iter().map(|(i, image)| (&checks[*i], image)).collect();
        Some(check::diagnosis(task, &pairs, candidates))
    }

    /// Draws mistake `m` of `task` (its text of the task's file) from each view the task
    /// failed on; `None` when it does not build with the reference.
    fn start_mistake(&mut self, task: &LoadedTask, m: usize, text: &str) -> Option<Vec<(usize, Picture)>> {
        let file = [NamedText { name: &task.task.file, text }];
        let set = check::splice(&self.reference, task.lab(), task, &file, None).ok()?;
        let checks = task.checks(false);
        let student: Vec<usize> = self.failed.get(&task.task.id)?.iter().map(|(i, _)| *i).collect();
        let mut pictures = Vec::new();
        for i in student {
            let key = (task.task.id.clone(), i, m);
            let picture = match self.mistake_pictures.contains_key(&key) {
                true => Picture::Kept,
                false => {
                    let check = &checks[i];
                    let role = Role::Mistakes(task.task.id.clone());
                    match self.render(check.scene(), role, &set, &check.request(check.scene())) {
                        Ok(p) => Picture::Pending(p),
                        Err(e) => {
                            log::warn!("a known mistake of {} does not render: {e}", task.task.id);
                            return None;
                        }
                    }
                }
            };
            pictures.push((i, picture));
        }
        Some(pictures)
    }
}

impl Run {
    /// Whether the run's pictures are judged and it looks for the hint of a failed task.
    pub fn diagnosing(&self) -> bool {
        self.diagnosing.is_some()
    }

    /// Whether the run checks `task`.
    fn checks(&self, task: &LoadedTask) -> bool {
        self.only.as_ref().is_none_or(|id| task.task.id == *id)
    }
}

impl TaskRun {
    /// Whether every picture the task waits for has arrived.
    fn arrived(&self, gpu: &Gpu) -> bool {
        self.views
            .iter()
            .all(|(_, references, student)| student.is_ready(gpu) && references.iter().all(|r| r.ready(gpu)))
    }
}
