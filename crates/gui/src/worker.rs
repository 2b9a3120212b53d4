//! The render worker: a thread with its own device that compiles shaders, renders the
//! student's and the reference's pictures and runs the grader's checks, so the UI thread never
//! waits on the GPU — a slow or endless shader cannot freeze the window.

use shadelab_grade::report::TaskReport;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::shader::Diagnostic;
use shadelab_render::{Gpu, RenderRequest, Renderer, Scene};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

/// One picture pair to make.
#[derive(Clone, Debug)]
pub struct Job {
    pub id: u64,
    /// Scene file; renderers are kept per scene.
    pub scene_path: PathBuf,
    pub request: RenderRequest,
}

pub enum Command {
    /// (Re)load the student's shaders from this folder.
    Load(PathBuf),
    Render(Job),
    /// Grade the task's public views with the student's folder.
    Check {
        task: String,
        shaders: PathBuf,
    },
    /// Grade the public views of every task of a lab (the task panel's live status).
    CheckLab {
        lab: String,
        shaders: PathBuf,
    },
}

pub struct Images {
    pub job: u64,
    pub student: image::RgbaImage,
    pub reference: image::RgbaImage,
    /// FLIP heat map of student vs reference.
    pub diff: image::RgbaImage,
    pub flip_mean: f32,
    pub student_time: Duration,
}

pub enum Event {
    /// The student's shaders compiled (how long read + check + pipelines took), or not: then
    /// the last good ones keep rendering.
    Loaded(Result<Duration, Vec<Diagnostic>>),
    Frame(Box<Images>),
    Checked(Result<Box<TaskReport>, String>),
    /// Verdicts of a lab's tasks on their public views.
    LabChecked(Vec<TaskReport>),
    Failed(String),
}

pub struct Worker {
    commands: Sender<Command>,
    pub events: Receiver<Event>,
}

impl Worker {
    /// Starts the thread; `wake` is called after every event (the UI's repaint request).
    pub fn spawn(root: PathBuf, wake: impl Fn() + Send + 'static) -> Self {
        let (commands, inbox) = channel();
        let (outbox, events) = channel();
        std::thread::Builder::new()
            .name("shadelab render".into())
            .spawn(move || {
                let send = |event| {
                    let _ = outbox.send(event);
                    wake();
                };
                match Gpu::headless() {
                    Ok(gpu) => State::new(gpu, root).run(inbox, &send),
                    Err(e) => send(Event::Failed(e.to_string())),
                }
            })
            .expect("a thread can be spawned");
        Self { commands, events }
    }

    pub fn send(&self, command: Command) {
        let _ = self.commands.send(command);
    }

    /// A handle for other threads (the file watcher) to send commands with.
    pub fn sender(&self) -> CommandSender {
        CommandSender(self.commands.clone())
    }
}

#[derive(Clone)]
pub struct CommandSender(Sender<Command>);

impl CommandSender {
    pub fn send(&self, command: Command) {
        let _ = self.0.send(command);
    }
}

struct State {
    gpu: Gpu,
    root: PathBuf,
    shaders: Option<PathBuf>,
    /// Per scene: the student's renderer and the reference's.
    renderers: HashMap<PathBuf, (Renderer, Renderer)>,
    grader: Option<Grader>,
}

impl State {
    fn new(gpu: Gpu, root: PathBuf) -> Self {
        Self { gpu, root, shaders: None, renderers: HashMap::new(), grader: None }
    }

    fn run(mut self, inbox: Receiver<Command>, send: &dyn Fn(Event)) {
        while let Ok(first) = inbox.recv() {
            // Only the newest render request matters; loads and checks run in order.
            let mut latest_job = None;
            let mut latest_lab_check = None;
            for command in std::iter::once(first).chain(inbox.try_iter()) {
                match command {
                    Command::Render(job) => latest_job = Some(job),
                    Command::CheckLab { lab, shaders } => latest_lab_check = Some((lab, shaders)),
                    Command::Load(dir) => {
                        self.shaders = Some(dir);
                        send(Event::Loaded(self.reload_all()));
                    }
                    Command::Check { task, shaders } => send(Event::Checked(self.check(&task, &shaders))),
                }
            }
            if let Some(job) = latest_job {
                match self.render(&job) {
                    Ok(images) => send(Event::Frame(Box::new(images))),
                    Err(e) => send(Event::Failed(e)),
                }
            }
            if let Some((lab, shaders)) = latest_lab_check {
                match self.check_lab(&lab, &shaders) {
                    Ok(reports) => send(Event::LabChecked(reports)),
                    Err(e) => send(Event::Failed(e)),
                }
            }
        }
    }

    /// Reloads the student's shaders into every scene's renderer; the first failure's
    /// diagnostics are returned (the others keep their last good shaders too).
    fn reload_all(&mut self) -> Result<Duration, Vec<Diagnostic>> {
        let Some(dir) = &self.shaders else { return Ok(Duration::ZERO) };
        if self.renderers.is_empty() {
            // Nothing compiled yet; the first render loads the shaders with its renderers.
            return Ok(Duration::ZERO);
        }
        let started = Instant::now();
        let mut errors = Vec::new();
        for (student, _) in self.renderers.values_mut() {
            if let Err(d) = student.load_shaders(dir) {
                errors = d;
            }
        }
        if errors.is_empty() { Ok(started.elapsed()) } else { Err(errors) }
    }

    fn renderers(&mut self, scene_path: &PathBuf) -> Result<&mut (Renderer, Renderer), String> {
        if !self.renderers.contains_key(scene_path) {
            let scene = Scene::load(scene_path).map_err(|e| e.to_string())?;
            let assets = self.root.join("assets");
            let mut student = Renderer::new(&self.gpu, scene.clone(), &assets).map_err(|e| e.to_string())?;
            let mut reference = Renderer::new(&self.gpu, scene, &assets).map_err(|e| e.to_string())?;
            reference.load_shaders(&self.root.join("solutions")).map_err(|d| format!("reference: {}", d[0]))?;
            if let Some(dir) = &self.shaders {
                // A broken file leaves the student's renderer without shaders until a good
                // save; the UI shows the diagnostics it gets from `Load`.
                let _ = student.load_shaders(dir);
            }
            self.renderers.insert(scene_path.clone(), (student, reference));
        }
        Ok(self.renderers.get_mut(scene_path).expect("just inserted"))
    }

    fn render(&mut self, job: &Job) -> Result<Images, String> {
        let (student, reference) = self.renderers(&job.scene_path)?;
        let reference_frame = reference.render(&job.request).map_err(|e| e.to_string())?;
        let reference_image = reference_frame.image.to_rgba8();
        let (student_image, student_time) = match student.render(&job.request) {
            Ok(frame) => (frame.image.to_rgba8(), frame.timings.render),
            // No good shaders yet: show a neutral grey so the compare views still line up.
            Err(_) => (
                image::RgbaImage::from_pixel(
                    reference_image.width(),
                    reference_image.height(),
                    image::Rgba([60, 60, 60, 255]),
                ),
                Duration::ZERO,
            ),
        };
        let threshold = shadelab_grade::manifest::Output::Final.default_threshold();
        let comparison = shadelab_grade::metric::compare(&reference_image, &student_image, &threshold);
        let diff = image::DynamicImage::ImageRgb8(comparison.heat_map).to_rgba8();
        Ok(Images {
            job: job.id,
            student: student_image,
            reference: reference_image,
            diff,
            flip_mean: comparison.scores.flip_mean,
            student_time,
        })
    }

    fn grader(&mut self) -> Result<&mut Grader, String> {
        if self.grader.is_none() {
            self.grader = Some(Grader::new(&self.gpu, &self.root).map_err(|e| e.to_string())?);
        }
        Ok(self.grader.as_mut().expect("just made"))
    }

    fn check_lab(&mut self, lab: &str, shaders: &std::path::Path) -> Result<Vec<TaskReport>, String> {
        let grader = self.grader()?;
        let only: Vec<String> = grader.tasks().iter().filter(|t| t.lab() == lab).map(|t| t.task.id.clone()).collect();
        let submission = Submission::open(shaders)?;
        Ok(grader.grade(&submission, &GradeOptions { hidden: false, only, out: None, skip_hints: true }).tasks)
    }

    fn check(&mut self, task: &str, shaders: &std::path::Path) -> Result<Box<TaskReport>, String> {
        let grader = self.grader()?;
        let submission = Submission::open(shaders)?;
        let options = GradeOptions { hidden: false, only: vec![task.to_owned()], out: None, skip_hints: false };
        let report = grader.grade(&submission, &options);
        report.tasks.into_iter().next().map(Box::new).ok_or_else(|| format!("no task `{task}`"))
    }
}
