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
use shadelab_render::{FloatImage, Gpu, RenderRequest, Renderer, Scene};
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
    assets: MemoryAssets,
    tasks: Vec<LoadedTask>,
    reference: ShaderSet,
    /// By the scene's JSON and the role.
    renderers: HashMap<(String, Role), Renderer>,
    /// The reference's pictures: by task, check and scene (see [`ViewCheck::scenes`]).
    references: HashMap<(String, usize, usize), FloatImage>,
}

/// A picture a check waits for.
enum Picture {
    Pending(PendingImage),
    Arrived(FloatImage),
}

impl Picture {
    fn ready(&self, gpu: &Gpu) -> bool {
        match self {
            Picture::Pending(p) => p.is_ready(gpu),
            Picture::Arrived(_) => true,
        }
    }

    fn take(self) -> Result<FloatImage, String> {
        match self {
            Picture::Pending(p) => p.take().map_err(|e| e.to_string()),
            Picture::Arrived(image) => Ok(image),
        }
    }
}

/// One task of a check under way: its report so far (an error ends it early), and per check
/// of [`LoadedTask::checks`] the reference's pictures and the student's.
struct TaskRun {
    report: TaskReport,
    views: Vec<(usize, Vec<Picture>, Picture)>,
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
        Self { gpu: gpu.clone(), assets, tasks, reference, renderers: HashMap::new(), references: HashMap::new() }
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
                let picture = match self.references.get(&(id.clone(), i, s)) {
                    Some(image) => Ok(Picture::Arrived(image.clone())),
                    None => self.render(scene, Role::Reference, &reference, &view.request(scene)),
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
    ) -> Result<Picture, String> {
        let key = (serde_json::to_string(scene).map_err(|e| e.to_string())?, role);
        let renderer = match self.renderers.entry(key) {
            std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::hash_map::Entry::Vacant(slot) => {
                slot.insert(Renderer::new(&self.gpu, scene.clone(), &self.assets).map_err(|e| e.to_string())?)
            }
        };
        renderer.set_shaders(shaders).map_err(|d| d.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))?;
        Ok(Picture::Pending(renderer.render_later(request).map_err(|e| e.to_string())?))
    }

    /// The check's reports once every picture has arrived (the reference's are kept for the
    /// next check); `None` while some are on their way.
    pub fn poll(&mut self, run: &mut Run) -> Option<Vec<TaskReport>> {
        if !self.start_tasks(run) {
            return None;
        }
        let waiting = run.tasks.iter().flat_map(|t| &t.views).any(|(_, references, student)| {
            references.iter().chain(std::iter::once(student)).any(|p| !p.ready(&self.gpu))
        });
        if waiting {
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
            let pictures: Result<Vec<FloatImage>, String> = references.into_iter().map(Picture::take).collect();
            let (references, student) = match pictures.and_then(|r| Ok((r, student.take()?))) {
                Ok(pair) => pair,
                Err(e) => {
                    report.error = Some(format!("a picture did not come back from the device: {e}"));
                    report.views.clear();
                    return report;
                }
            };
            for (s, image) in references.iter().enumerate() {
                self.references.insert((task.task.id.clone(), i, s), image.clone());
            }
            let check = &checks[i];
            let judged = check.judge(&references.iter().collect::<Vec<_>>(), &student);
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
        let arrived = run
            .tasks
            .iter()
            .filter(|t| t.views.iter().all(|(_, r, s)| r.iter().chain(Some(s)).all(|p| p.ready(&self.gpu))))
            .count();
        (arrived, self.tasks.len())
    }
}
