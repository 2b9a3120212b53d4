//! The workbench's state: the tasks, the lab's switches and camera, the student's shader
//! status, the render worker and the checker with their watchdog, and the news they send.
//! What is drawn of it, and the keys and clicks that change it, are in `panels.rs`.

use crate::camera::FlyCamera;
use crate::watcher::{self, Watcher};
use crate::worker::{Activity, Command, Event, Images, Job, Measure, Worker};
use egui::{TextureHandle, TextureOptions};
use shadelab_grade::manifest::{LoadedTask, load_tasks};
use shadelab_grade::report::{TaskReport, Verdict};
use shadelab_render::inspect::Comparison;
use shadelab_render::shader::Diagnostic;
use shadelab_render::{CompareMode, Control, Lab, Msaa, RenderRequest, Switches, View};
use std::path::PathBuf;
use std::time::Duration;

/// Units per second of the W/A/S/D/E/Q keys, as in the original lab.
pub(crate) const FLY_SPEED: f64 = 50.0;
/// The longest light animation of the labs: the shadow lab's orbit, 360° at 50°/s.
pub(crate) const TIME_RANGE: f64 = 7.2;
/// Rendering is on the CPU here: cap the viewport's pixel count.
pub(crate) const MAX_RENDER_SIZE: [u32; 2] = [720, 540];
/// How long a compile or a frame may take before the watchdog gives up on it: a frame takes
/// 10–60 ms here and a first compile up to a second, so 5 s means a shader that loops for
/// very long. Grading takes longer, so checks get ten times as much.
pub const WATCHDOG: Duration = Duration::from_secs(5);

/// Where the student's shaders stand.
#[derive(Clone, Debug, PartialEq)]
pub enum ShaderStatus {
    Loading,
    Good {
        reload: Duration,
    },
    /// The last good shaders keep rendering.
    Broken(Vec<Diagnostic>),
}

/// A task's live status in the task panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskStatus {
    Checking,
    CompileError,
    Failing,
    Passing,
    /// Grading it outlasted the watchdog.
    TooSlow,
}

/// What the command line chose.
#[derive(Clone, Debug)]
pub struct Options {
    pub root: PathBuf,
    pub shaders: PathBuf,
    pub task: Option<String>,
    pub compare: CompareMode,
    /// See [`WATCHDOG`].
    pub watchdog: Duration,
}

pub struct Workbench {
    pub(crate) options: Options,
    pub(crate) tasks: Vec<LoadedTask>,
    pub(crate) selected: usize,
    pub(crate) compare: CompareMode,
    pub(crate) wipe: f32,
    pub time: f64,
    pub playing: bool,
    /// The lab's switches, and what the picture shows (the final image or a lab's view).
    pub switches: Switches,
    pub msaa: bool,
    /// Frame, reload and difference figures in the toolbar (off for reproducible snapshots).
    pub readouts: bool,
    pub(crate) camera: FlyCamera,
    pub status: ShaderStatus,
    /// A message for the user (an invalid switch combination, a failed render).
    pub notice: Option<String>,
    /// Set when the watchdog gave up on a command; cleared by the next good compile.
    pub stalled: Option<String>,
    /// Set when the device was lost and replaced.
    pub recovered: Option<String>,
    pub check: Option<Result<TaskReport, String>>,
    pub(crate) checking: bool,
    pub(crate) worker: Worker,
    /// A second worker, with its own device, that grades the lab's tasks after every
    /// reload, so the task panel's status never holds up the view.
    pub(crate) checker: Worker,
    /// Per task id: its verdict on the public views after the last reload.
    pub task_status: std::collections::HashMap<String, TaskStatus>,
    pub(crate) _watcher: Option<Watcher>,
    pub(crate) textures: Option<[TextureHandle; 3]>,
    pub(crate) last_frame: Option<Images>,
    /// The job and FLIP mean of the last FLIP difference, which arrives after its frame.
    pub(crate) difference: Option<(u64, f32)>,
    /// What the heat map on screen measures: FLIP, or while the camera moves the colour
    /// difference of each pair.
    pub(crate) heat_map: Option<Measure>,
    /// A reload is waiting for its frame before the lab's live status is graded: the checker
    /// shares the CPU with the render worker, and the picture comes first.
    pub(crate) check_after_frame: bool,
    pub(crate) job_id: u64,
    /// Pixels of the pictures the worker renders, following the viewport's size.
    pub(crate) render_size: [u32; 2],
    pub(crate) in_flight: bool,
    pub(crate) dirty: bool,
    pub(crate) markdown: egui_commonmark::CommonMarkCache,
    /// The selected task's instructions, read when it is selected.
    pub(crate) instructions: String,
    /// The pixel inspector, while a pixel is pinned.
    pub(crate) inspector: Option<PixelInspector>,
    /// The scene of the manifest view Check jumped to, when it is not the task's (its path
    /// in the manifest).
    pub(crate) view_scene: Option<String>,
}

/// A pinned pixel and what the inspector said of it.
pub struct PixelInspector {
    /// In the render's pixels.
    pub pixel: [u32; 2],
    /// The job the last question was about: asked again when a newer frame rests.
    pub(crate) asked: u64,
    /// `None` until the first answer.
    pub comparison: Option<Result<Comparison, String>>,
}

impl Workbench {
    pub fn new(ctx: &egui::Context, options: Options) -> Result<Self, String> {
        let tasks = load_tasks(&options.root.join("tasks")).map_err(|e| e.to_string())?;
        if tasks.is_empty() {
            return Err(format!("no tasks in {}", options.root.join("tasks").display()));
        }
        let selected = match &options.task {
            Some(id) => tasks.iter().position(|t| &t.task.id == id).ok_or_else(|| {
                let known: Vec<_> = tasks.iter().map(|t| t.task.id.as_str()).collect();
                format!("unknown task `{id}` (known: {})", known.join(", "))
            })?,
            None => tasks.iter().position(|t| t.lab() == Lab::ALL[0]).unwrap_or(0),
        };
        let wake = ctx.clone();
        let worker = Worker::spawn(options.root.clone(), move || wake.request_repaint());
        let wake = ctx.clone();
        let checker = Worker::spawn(options.root.clone(), move || wake.request_repaint());
        let reload = ctx.clone();
        let commands = worker.sender();
        let shaders = options.shaders.clone();
        let watcher = watcher::watch(&options.shaders, move || {
            commands.send(Command::Load(shaders.clone()));
            reload.request_repaint();
        })
        .map_err(|e| log::warn!("{e}; saves will not reload"))
        .ok();
        let camera = FlyCamera::from_scene(&tasks[selected].scene.camera);
        let compare = options.compare;
        let mut app = Self {
            options,
            tasks,
            selected,
            compare,
            wipe: 0.5,
            time: 2.0,
            playing: false,
            switches: Switches::default(),
            msaa: true,
            readouts: true,
            camera,
            status: ShaderStatus::Loading,
            notice: None,
            stalled: None,
            recovered: None,
            check: None,
            checking: false,
            worker,
            checker,
            task_status: Default::default(),
            _watcher: watcher,
            textures: None,
            last_frame: None,
            difference: None,
            heat_map: None,
            check_after_frame: false,
            job_id: 0,
            render_size: [480, 360],
            in_flight: false,
            dirty: true,
            markdown: Default::default(),
            instructions: String::new(),
            inspector: None,
            view_scene: None,
        };
        app.select(selected);
        Ok(app)
    }

    /// Moves the animation to `time` seconds (the time slider).
    pub fn set_time(&mut self, time: f64) {
        self.time = time.rem_euclid(TIME_RANGE);
        self.dirty = true;
    }

    /// The picture on screen is the one the current settings ask for: nothing changed since
    /// the last request, and its frame and difference have arrived.
    pub fn settled(&self) -> bool {
        !self.dirty
            && !self.in_flight
            && self.frame_id() == Some(self.job_id)
            && self.difference.is_some_and(|(job, _)| job == self.job_id)
    }

    /// FLIP mean of the student's picture against the reference's, when it has arrived.
    pub fn flip_mean(&self) -> Option<f32> {
        self.difference.map(|(_, mean)| mean)
    }

    /// Whether a rendered frame is on screen (and which request made it).
    pub fn frame_id(&self) -> Option<u64> {
        self.last_frame.as_ref().map(|f| f.job)
    }

    /// How many times the watchdog replaced the render worker (0 before the first time).
    /// Read-only, for the watchdog's test: on a fast machine an abandoned frame may end by
    /// itself within any bound, so only the generation tells whether a new worker took over.
    pub fn worker_generation(&self) -> u64 {
        self.worker.generation()
    }

    /// The [`Self::worker_generation`] of the worker that drew the frame on screen: the
    /// watchdog's test checks that the fix was drawn by the new worker, not by the abandoned
    /// one finishing late.
    pub fn frame_worker(&self) -> Option<u64> {
        self.last_frame.as_ref().map(|f| f.worker)
    }

    /// The student's picture of the last frame, whole (none while the camera moves in the
    /// reference's view or the wipe).
    pub fn student_image(&self) -> Option<&image::RgbaImage> {
        self.last_frame.as_ref().and_then(Images::whole_student)
    }

    /// The reference's picture of the last frame, whole (none while the camera moves in the
    /// student's view or the wipe).
    pub fn reference_image(&self) -> Option<&image::RgbaImage> {
        self.last_frame.as_ref().and_then(Images::whole_reference)
    }

    pub fn compare(&self) -> CompareMode {
        self.compare
    }

    /// Shows `mode`; renders again when the last frame lacks a picture it shows.
    pub fn set_compare(&mut self, mode: CompareMode) {
        self.compare = mode;
        let shown = mode.shown(self.wipe, self.render_size[0]);
        let lacking = (shown.student() && self.student_image().is_none())
            || (shown.reference() && self.reference_image().is_none());
        self.dirty |= lacking;
    }

    pub fn task(&self) -> &LoadedTask {
        &self.tasks[self.selected]
    }

    pub fn tasks(&self) -> &[LoadedTask] {
        &self.tasks
    }

    pub fn select(&mut self, index: usize) {
        let lab_changed = self.tasks[index].lab() != self.task().lab() || self.status == ShaderStatus::Loading;
        self.selected = index;
        let path = self.options.root.join("tasks").join(&self.task().task.instructions);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| format!("cannot read {}: {e}", path.display()));
        self.instructions = format!("{text}\n\n{}", self.task().judging());
        self.view_scene = None;
        self.camera = FlyCamera::from_scene(&self.task().scene.camera);
        self.switches.sampling = self.task().scene.texture.as_ref().map(|t| t.sampling).unwrap_or_default();
        self.switches.pcf = self.task().task.pcf;
        let depth_map_task = self.task().task.outputs.iter().all(|o| *o == shadelab_grade::manifest::Output::DepthMap);
        self.switches.view = if depth_map_task { View::DepthMap } else { View::Final };
        self.check = None;
        self.dirty = true;
        if lab_changed {
            self.request_frame();
            self.worker.send(Command::Load(self.options.shaders.clone()));
        }
    }

    /// Where the camera stands (world space).
    pub fn camera_position(&self) -> [f64; 3] {
        self.camera.position.into()
    }

    /// The scene shown: the task's, or the one of the view Check jumped to.
    pub(crate) fn scene(&self) -> &shadelab_render::Scene {
        let task = self.task();
        self.view_scene.as_ref().and_then(|path| task.view_scenes.get(path)).unwrap_or(&task.scene)
    }

    fn scene_path(&self) -> PathBuf {
        let file = self.view_scene.as_ref().unwrap_or(&self.task().task.scene);
        self.options.root.join("tasks").join(file)
    }

    /// Shows a view of the selected task's manifest (a failing view in Check's result): its
    /// scene, camera, time, filtering and output, side by side with the reference.
    pub fn jump_to_view(&mut self, name: &str) -> bool {
        let task = self.task();
        let views = task.task.views.public.iter().chain(&task.task.views.hidden);
        let Some(spec) = views.into_iter().find(|v| v.name == name).cloned() else { return false };
        let output = spec.outputs.as_ref().unwrap_or(&task.task.outputs).first().copied();
        let pcf = spec.pcf.unwrap_or(task.task.pcf);
        self.view_scene = spec.scene.clone().filter(|path| task.view_scenes.contains_key(path));
        let scene = self.scene().clone();
        let camera = match &spec.camera {
            Some(pose) => {
                shadelab_render::scene::Camera { position: pose.position, target: pose.target, ..scene.camera.clone() }
            }
            None => scene.camera.clone(),
        };
        self.camera = FlyCamera::from_scene(&camera);
        self.time = spec.time.rem_euclid(TIME_RANGE);
        self.playing = false;
        self.switches.sampling = spec.sampling.or(scene.texture.as_ref().map(|t| t.sampling)).unwrap_or_default();
        self.switches.pcf = pcf;
        self.switches.view = output.map(|o| o.view()).filter(|v| self.lab().draw(*v).is_some()).unwrap_or(View::Final);
        self.set_compare(CompareMode::SideBySide);
        self.dirty = true;
        true
    }

    pub(crate) fn lab(&self) -> Lab {
        self.task().lab()
    }

    /// Whether `control` is on now.
    pub(crate) fn is_on(&self, control: Control) -> bool {
        self.switches.is_on(control)
    }

    /// Shows `view` (the final image or one of the lab's views).
    pub fn show_view(&mut self, view: View) {
        self.switches.view = view;
        self.dirty = true;
    }

    /// The views the lab can show: the final image first.
    pub fn views(&self) -> Vec<View> {
        let lab = self.lab();
        std::iter::once(View::Final).chain(lab.spec().views.iter().map(|v| v.view)).collect()
    }

    /// Flips `control` (its checkbox or its key).
    pub(crate) fn toggle(&mut self, control: Control) {
        let notice = self.switches.toggle(control);
        if matches!(control, Control::Mipmaps | Control::Anisotropy) {
            self.notice = notice;
        }
        self.dirty = true;
    }

    /// What the current settings ask the renderer for, at the viewport's size.
    fn request(&self) -> RenderRequest {
        let size = self.render_size;
        let scene = self.scene();
        let mut r = RenderRequest::new(scene, size[0], size[1], self.time);
        r.msaa = if self.msaa { Msaa::X4 } else { Msaa::Off };
        r.camera = Some(self.camera.to_camera(&scene.camera));
        let lab = self.lab();
        self.switches.apply(lab, &mut r);
        r
    }

    /// The current settings as job `self.job_id`.
    fn job(&self) -> Job {
        let shown = self.compare.shown(self.wipe, self.render_size[0]);
        Job { id: self.job_id, scene_path: self.scene_path(), request: self.request(), shown }
    }

    pub(crate) fn request_frame(&mut self) {
        self.job_id += 1;
        self.worker.send(Command::Render(self.job()));
        self.in_flight = true;
        self.dirty = false;
    }

    /// Pins `pixel` (of the render) and asks both sides' values there.
    pub fn inspect(&mut self, pixel: [u32; 2]) {
        let keep = self.inspector.take().filter(|i| i.pixel == pixel).and_then(|i| i.comparison);
        self.inspector = Some(PixelInspector { pixel, asked: 0, comparison: keep });
        self.ask_inspector();
    }

    /// The pinned pixel's values, once they have come.
    pub fn inspection(&self) -> Option<&Result<Comparison, String>> {
        self.inspector.as_ref().and_then(|i| i.comparison.as_ref())
    }

    pub fn close_inspector(&mut self) {
        self.inspector = None;
    }

    /// Asks the worker about the pinned pixel in the current picture.
    fn ask_inspector(&mut self) {
        let (job, size) = (self.job(), self.render_size);
        let depth_map = self.switches.view == View::DepthMap;
        let Some(inspector) = &mut self.inspector else { return };
        inspector.pixel = [inspector.pixel[0].min(size[0] - 1), inspector.pixel[1].min(size[1] - 1)];
        if depth_map {
            inspector.comparison = Some(Err(
                "the depth map is the light's picture, not a fragment of the scene: inspect the final image or the shadow term"
                    .into(),
            ));
            return;
        }
        inspector.asked = job.id;
        self.worker.send(Command::Inspect { pixel: inspector.pixel, job });
    }

    /// Grades the selected task on its public views, with hints (the Check button).
    pub(crate) fn start_check(&mut self) {
        self.checking = true;
        self.worker.send(Command::Check { task: self.task().task.id.clone(), shaders: self.options.shaders.clone() });
    }

    /// Grades the current lab's tasks on their public views, on the checker.
    pub(crate) fn check_lab(&mut self) {
        let lab = self.lab();
        for t in self.tasks.iter().filter(|t| t.lab() == lab) {
            self.task_status.insert(t.task.id.clone(), TaskStatus::Checking);
        }
        self.checker.send(Command::CheckLab { lab, shaders: self.options.shaders.clone() });
    }

    /// Applies the workers' news.
    pub(crate) fn receive(&mut self, ctx: &egui::Context) {
        while let Ok(event) = self.checker.events.try_recv() {
            if let Event::LabChecked(reports) = event {
                for r in reports {
                    let status = match r.verdict() {
                        Verdict::Pass => TaskStatus::Passing,
                        Verdict::Fail => TaskStatus::Failing,
                        Verdict::Error => TaskStatus::CompileError,
                    };
                    // Only answers to the latest request count; a compile error seen since stays.
                    if self.task_status.get(&r.id) == Some(&TaskStatus::Checking) {
                        self.task_status.insert(r.id, status);
                    }
                }
            }
        }
        while let Ok(event) = self.worker.events.try_recv() {
            match event {
                Event::Loaded(Ok(reload)) => {
                    self.status = ShaderStatus::Good { reload };
                    self.stalled = None;
                    self.dirty = true;
                    self.check_after_frame = true;
                }
                Event::Loaded(Err(diagnostics)) => {
                    self.status = ShaderStatus::Broken(diagnostics);
                    let lab = self.task().lab().to_owned();
                    for t in self.tasks.iter().filter(|t| t.lab() == lab) {
                        self.task_status.insert(t.task.id.clone(), TaskStatus::CompileError);
                    }
                }
                Event::LabChecked(_) => {}
                Event::Frame(images) => {
                    self.in_flight = false;
                    let picture = |image: &image::RgbaImage| {
                        let size = [image.width() as usize, image.height() as usize];
                        egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw())
                    };
                    let [student, reference] = [&images.student, &images.reference].map(|p| p.as_ref().map(picture));
                    let textures = self.textures.get_or_insert_with(|| {
                        // Until a picture arrives, it is blank (the difference follows its pair).
                        let blank = egui::ColorImage::filled([1, 1], egui::Color32::BLACK);
                        ["student", "reference", "diff"]
                            .map(|name| ctx.load_texture(name, blank.clone(), TextureOptions::LINEAR))
                    });
                    let columns = images.parts.map_or([None; 2], |columns| columns.map(Some));
                    let whole = [self.render_size[0] as usize, self.render_size[1] as usize];
                    for ((texture, picture), column) in textures.iter_mut().zip([student, reference]).zip(columns) {
                        match (picture, column) {
                            (Some(picture), None) => texture.set(picture, TextureOptions::LINEAR),
                            // A part goes where it lies in the whole picture, which the whole
                            // pair replaces once the camera rests.
                            (Some(picture), Some(column)) => {
                                if texture.size() != whole {
                                    let blank = egui::ColorImage::filled(whole, egui::Color32::BLACK);
                                    texture.set(blank, TextureOptions::LINEAR);
                                }
                                if column as usize + picture.size[0] <= whole[0] && picture.size[1] == whole[1] {
                                    texture.set_partial([column as usize, 0], picture, TextureOptions::LINEAR);
                                }
                            }
                            (None, _) => {}
                        }
                    }
                    self.last_frame = Some(*images);
                    self.notice = None;
                    if std::mem::take(&mut self.check_after_frame) {
                        self.check_lab();
                    }
                }
                Event::Difference(difference) => {
                    if let Some([_, _, diff]) = &mut self.textures {
                        let image = &difference.heat_map;
                        let size = [image.width() as usize, image.height() as usize];
                        diff.set(
                            egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw()),
                            TextureOptions::LINEAR,
                        );
                    }
                    self.heat_map = Some(difference.measure);
                    let Measure::Flip { mean } = difference.measure else { continue };
                    self.difference = Some((difference.job, mean));
                    // The camera rests on a new picture: the pinned pixel's values follow it.
                    if self.inspector.as_ref().is_some_and(|i| i.asked != difference.job) {
                        self.ask_inspector();
                    }
                }
                Event::Inspected(answer) => {
                    if let Some(inspector) = &mut self.inspector
                        && inspector.pixel == answer.pixel
                    {
                        inspector.comparison = Some(answer.comparison);
                    }
                }
                Event::Checked(result) => {
                    self.checking = false;
                    self.check = Some(result.map(|r| *r));
                }
                Event::Failed(message) => {
                    self.in_flight = false;
                    self.notice = Some(message);
                    if std::mem::take(&mut self.check_after_frame) {
                        self.check_lab();
                    }
                }
                Event::DeviceLost(why) => {
                    self.recovered = Some(format!("The graphics device was lost ({why}); a new one took over."));
                }
            }
        }
    }

    /// Gives up on a worker whose command outlasted the watchdog: it may never finish, and
    /// cannot be interrupted, so a new worker takes over. The render worker comes back without
    /// the student's shaders: the next save loads them.
    pub(crate) fn watchdog(&mut self) {
        let limit =
            |activity| if activity == Activity::Checking { self.options.watchdog * 10 } else { self.options.watchdog };
        if let Some((elapsed, activity)) = self.worker.busy()
            && elapsed > limit(activity)
        {
            self.worker.restart();
            self.in_flight = false;
            self.checking = false;
            self.dirty = true;
            self.stalled = Some(format!(
                "Stopped waiting after {:.1} s of {}: does a loop in your shader run for very long? \
                 Your picture is paused until your next save.",
                elapsed.as_secs_f64(),
                activity.describe()
            ));
        }
        if let Some((elapsed, activity)) = self.checker.busy()
            && elapsed > limit(activity)
        {
            self.checker.restart();
            for status in self.task_status.values_mut().filter(|s| **s == TaskStatus::Checking) {
                *status = TaskStatus::TooSlow;
            }
        }
    }
}
