//! The page's Check: the open lab's tasks judged on their public views by the grader's own
//! rules ([`shadelab_grade::check`]): each task's functions put into the reference, rendered
//! from each view, and compared with the reference's renders in the task's unit and tolerance.
//!
//! A browser cannot wait for the GPU, so a check is queued whole (every picture drawn and its
//! copy back started at once) and judged once every copy has arrived, asked each frame. The
//! reference's pictures never change, so each is read back once per page.

use shadelab_grade::check::{self, ViewCheck};
use shadelab_grade::manifest::LoadedTask;
use shadelab_grade::report::{TaskReport, ViewReport};
use shadelab_render::assets::MemoryAssets;
use shadelab_render::shader::ShaderSet;
use shadelab_render::target::PendingImage;
use shadelab_render::{FloatImage, Gpu, RenderError, RenderRequest, Renderers, Scene};
use std::collections::HashMap;

/// Whose code a renderer draws: the reference's, or one task's functions in it (a renderer
/// each, so a task whose functions did not change is not compiled again).
#[derive(Clone, PartialEq, Eq, Hash)]
enum Role {
    Reference,
    Task(String),
}

/// What checks the open lab: its tasks, the reference, and the renderers and reference
/// pictures kept between checks.
pub struct Checker {
    gpu: Gpu,
    tasks: Vec<LoadedTask>,
    reference: ShaderSet,
    /// By the scene's JSON and the role.
    renderers: Renderers<(String, Role), MemoryAssets>,
    /// The reference's pictures: by [`PictureKey`].
    references: HashMap<PictureKey, FloatImage>,
}

/// A reference picture's place: the task, the check's index in [`LoadedTask::checks`] and
/// the scene's in [`ViewCheck::scenes`].
type PictureKey = (String, usize, usize);

/// A reference picture a check waits for, or one kept from an earlier check.
enum Reference {
    Pending(PendingImage),
    Kept,
}

impl Reference {
    fn ready(&self, gpu: &Gpu) -> bool {
        match self {
            Reference::Pending(p) => p.is_ready(gpu),
            Reference::Kept => true,
        }
    }
}

/// One task of a check under way: its report so far (an error ends it early), and per check
/// of [`LoadedTask::checks`] the reference's pictures and the student's.
struct TaskRun {
    report: TaskReport,
    views: Vec<(usize, Vec<Reference>, PendingImage)>,
}

/// A check under way: the tasks started, and the student's files for those still to start.
pub struct Run {
    student: ShaderSet,
    tasks: Vec<TaskRun>,
}

/// How long one frame may spend starting tasks: compiling a task's renderer and queueing its
/// pictures takes a few hundred milliseconds on a CPU device, and the page should keep
/// answering the pointer and the keys meanwhile.
const FRAME_BUDGET: web_time::Duration = web_time::Duration::from_millis(40);

impl Checker {
    pub fn new(gpu: &Gpu, assets: MemoryAssets, tasks: Vec<LoadedTask>, reference: ShaderSet) -> Self {
        Self { gpu: gpu.clone(), tasks, reference, renderers: Renderers::new(gpu, assets), references: HashMap::new() }
    }

    /// The lab's tasks, in id order.
    pub fn tasks(&self) -> &[LoadedTask] {
        &self.tasks
    }

    /// A check of `student` (the lab's files as the student has them): [`Checker::poll`]
    /// queues its pictures a few tasks a frame, then judges them once they have arrived.
    pub fn start(&self, student: &ShaderSet) -> Run {
        Run { student: student.clone(), tasks: Vec::new() }
    }

    /// Starts the run's next tasks, for up to [`FRAME_BUDGET`] (one task at least); whether
    /// every task has started.
    fn start_tasks(&mut self, run: &mut Run) -> bool {
        let started = web_time::Instant::now();
        let tasks = std::mem::take(&mut self.tasks);
        while let Some(task) = tasks.get(run.tasks.len()) {
            let next = self.start_task(task, &run.student);
            run.tasks.push(next);
            if started.elapsed() >= FRAME_BUDGET {
                break;
            }
        }
        let all = run.tasks.len() == tasks.len();
        self.tasks = tasks;
        all
    }

    fn start_task(&mut self, task: &LoadedTask, student: &ShaderSet) -> TaskRun {
        let mut run = TaskRun { report: TaskReport::new(&task.task), views: Vec::new() };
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
                    true => Ok(Reference::Kept),
                    false => {
                        self.render(scene, Role::Reference, &reference, &view.request(scene)).map(Reference::Pending)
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
    /// next check); `None` while some are on their way.
    pub fn poll(&mut self, run: &mut Run) -> Option<Vec<TaskReport>> {
        if !self.start_tasks(run) {
            return None;
        }
        if !run.tasks.iter().all(|t| t.arrived(&self.gpu)) {
            return None;
        }
        let runs = std::mem::take(&mut run.tasks);
        let tasks = std::mem::take(&mut self.tasks);
        let reports = runs.into_iter().zip(&tasks).map(|(run, task)| self.judge(task, run)).collect();
        self.tasks = tasks;
        Some(reports)
    }

    fn judge(&mut self, task: &LoadedTask, run: TaskRun) -> TaskReport {
        let TaskRun { mut report, views } = run;
        let checks: Vec<ViewCheck> = task.checks(false);
        for (i, references, student) in views {
            let key = |s| (task.task.id.clone(), i, s);
            let arrived = references.into_iter().enumerate().try_for_each(|(s, picture)| {
                if let Reference::Pending(p) = picture {
                    self.references.insert(key(s), p.take()?);
                }
                Ok(())
            });
            let student = match arrived.and_then(|()| student.take()) {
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
        }
        if report.error.is_none() {
            report.tally();
        }
        report
    }

    /// Tasks whose pictures have all arrived, and tasks.
    pub fn progress(&self, run: &Run) -> (usize, usize) {
        (run.tasks.iter().filter(|t| t.arrived(&self.gpu)).count(), self.tasks.len())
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
