//! The session: one state for everything the workbench shows, changed by [`Event`]s, asking
//! for work by [`Effect`]s.

use crate::camera::FlyCamera;
use crate::effect::{Effect, Frame};
use crate::event::Event;
use crate::kept::SavedView;
use crate::measurement::{MeasureResult, Truth};
use shadelab_grade::manifest::{LoadedTask, Output};
use shadelab_grade::report::{TaskReport, Verdict};
use shadelab_render::inspect::Comparison;
use shadelab_render::scene::Sampling;
use shadelab_render::shader::Diagnostic;
use shadelab_render::{CompareMode, Control, Lab, Msaa, Parameter, RenderRequest, Scene, Switches, Tuning, View};
use std::collections::HashMap;
use std::time::Duration;

/// Units per second of the W/A/S/D/E/Q keys, as in the original lab.
pub const FLY_SPEED: f64 = 50.0;
/// The longest light animation of the labs: the shadow lab's orbit, 360° at 50°/s.
pub const TIME_RANGE: f64 = 7.2;
/// Where the animation starts: at 2 s the shadow lab's light is in front of the figure and
/// its shadow falls on the floor.
pub const START_TIME: f64 = 2.0;
/// The pictures' size until the platform says otherwise: what a CPU renderer (lavapipe,
/// SwiftShader) draws at an interactive rate.
pub const PICTURE: [u32; 2] = [480, 360];
/// The longest step the animation takes in one tick (s): a frame that took long (a compile)
/// does not make the light jump.
const MAX_TICK: f64 = 0.1;

/// Where the student's shaders stand.
#[derive(Clone, Debug, PartialEq)]
pub enum ShaderStatus {
    Loading,
    Good {
        /// How long the last compile took.
        reload: Duration,
    },
    /// The last good shaders keep drawing.
    Broken(Vec<Diagnostic>),
}

/// A task's live verdict in the task list, graded on its public views after every compile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskStatus {
    Checking,
    CompileError,
    Failing,
    Passing,
    /// Grading it outlasted the platform's limit.
    TooSlow,
}

/// Check's state: the selected task graded on its public views, with hints.
#[derive(Clone, Debug, Default)]
pub enum Check {
    #[default]
    Idle,
    /// Under way: the answer with this id is the one waited for.
    Running {
        id: u64,
    },
    Done(Result<Box<TaskReport>, String>),
}

/// A pinned pixel and what the inspector said of it.
#[derive(Clone, Debug)]
pub struct Inspector {
    /// In the pictures' pixels.
    pub pixel: [u32; 2],
    /// The frame the last question was about: asked again when a newer frame rests.
    asked: u64,
    /// `None` until the first answer.
    pub comparison: Option<Result<Comparison, String>>,
}

#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error("no tasks to open")]
    NoTasks,
    #[error("unknown task `{id}` (known: {})", known.join(", "))]
    UnknownTask { id: String, known: Vec<String> },
}

/// The last frame on screen: its id, and which whole pictures it brought.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct OnScreen {
    frame: u64,
    student: bool,
    reference: bool,
}

pub struct Session {
    tasks: Vec<LoadedTask>,
    selected: usize,
    compare: CompareMode,
    wipe: f32,
    time: f64,
    playing: bool,
    /// The lab's switches, and what the pictures show (the final image or a lab's view).
    switches: Switches,
    /// The scene's numbers the student chose in the parameters panel (the rest are the
    /// scene's): both pictures are drawn with them.
    tuning: Tuning,
    /// The views the student saved, each with its lab.
    saved: Vec<(Lab, SavedView)>,
    /// The pictures the camera rests on are measured against exact visibility.
    measuring: bool,
    /// The frame last asked to be measured, and the last measurement that came (its frame).
    measure_asked: Option<u64>,
    measurement: Option<(u64, MeasureResult)>,
    msaa: bool,
    camera: FlyCamera,
    /// The scene of the manifest view Check jumped to, when it is not the task's (its path in
    /// the manifest).
    view_scene: Option<String>,
    shaders: ShaderStatus,
    /// Per task id: its verdict on the public views after the last compile.
    live: HashMap<String, TaskStatus>,
    check: Check,
    checks: u64,
    inspector: Option<Inspector>,
    /// A message for the student (an invalid switch combination, a failed draw).
    notice: Option<String>,
    /// Set when the platform gave up on its work; cleared by the next good compile.
    stalled: Option<String>,
    /// Set when the device was lost and replaced.
    recovered: Option<String>,
    size: [u32; 2],
    /// The latest frame asked for.
    frame: u64,
    in_flight: bool,
    /// Something the pictures show changed since the latest frame was asked for.
    dirty: bool,
    on_screen: Option<OnScreen>,
    /// The frame and FLIP mean of the last difference, which arrives after its pictures.
    difference: Option<(u64, f32)>,
    /// A compile is waiting for its pictures before the lab's live verdicts are graded: the
    /// grading shares the CPU with the drawing, and the picture comes first.
    check_after_frame: bool,
    effects: Vec<Effect>,
}

impl Session {
    /// Opens `first` (a task id), or the first task of the first lab, showing `compare`. The
    /// first effects compile the lab's files and draw.
    pub fn new(tasks: Vec<LoadedTask>, first: Option<&str>, compare: CompareMode) -> Result<Self, SessionError> {
        if tasks.is_empty() {
            return Err(SessionError::NoTasks);
        }
        let selected = match first {
            Some(id) => tasks.iter().position(|t| t.task.id == id).ok_or_else(|| SessionError::UnknownTask {
                id: id.to_owned(),
                known: tasks.iter().map(|t| t.task.id.clone()).collect(),
            })?,
            None => tasks.iter().position(|t| t.lab() == Lab::ALL[0]).unwrap_or(0),
        };
        let camera = FlyCamera::from_scene(&tasks[selected].scene.camera);
        let mut session = Self {
            tasks,
            selected,
            compare,
            wipe: 0.5,
            time: START_TIME,
            playing: false,
            switches: Switches::default(),
            tuning: Tuning::default(),
            saved: Vec::new(),
            measuring: false,
            measure_asked: None,
            measurement: None,
            msaa: true,
            camera,
            view_scene: None,
            shaders: ShaderStatus::Loading,
            live: HashMap::new(),
            check: Check::Idle,
            checks: 0,
            inspector: None,
            notice: None,
            stalled: None,
            recovered: None,
            size: PICTURE,
            frame: 0,
            in_flight: false,
            dirty: true,
            on_screen: None,
            difference: None,
            check_after_frame: false,
            effects: Vec::new(),
        };
        session.select(selected, true);
        Ok(session)
    }

    /// Takes the work asked for since the last call, a frame last when the pictures are out
    /// of date and none is being drawn (so a moving camera is caught up with, not queued
    /// behind).
    pub fn effects(&mut self) -> Vec<Effect> {
        if self.dirty && !self.in_flight {
            self.frame += 1;
            self.in_flight = true;
            self.dirty = false;
            let frame = self.current_frame();
            self.effects.push(Effect::Render(frame));
        }
        std::mem::take(&mut self.effects)
    }

    /// Hands the session a frame's events, in order; whether any was more than the clock's
    /// tick (the app then draws the next frame at once, to show what the events changed).
    pub fn handle_all(&mut self, events: impl IntoIterator<Item = Event>) -> bool {
        let mut changed = false;
        for event in events {
            changed |= !matches!(event, Event::Tick(_));
            self.handle(event);
        }
        changed
    }

    pub fn handle(&mut self, event: Event) {
        match event {
            Event::Select(id) => {
                if let Some(index) = self.tasks.iter().position(|t| t.task.id == id)
                    && index != self.selected
                {
                    self.select(index, false);
                }
            }
            Event::SelectLab(lab) => {
                if lab != self.lab()
                    && let Some(index) = self.tasks.iter().position(|t| t.lab() == lab)
                {
                    self.select(index, false);
                }
            }
            Event::Compare(mode) => self.set_compare(mode),
            // The line moves over pictures already drawn: the parts a moving camera brings
            // follow the line with the next frame, and the whole pair once it rests.
            Event::Wipe(at) => self.wipe = at.clamp(0.0, 1.0),
            Event::Time(time) => {
                self.time = time.rem_euclid(TIME_RANGE);
                self.dirty = true;
            }
            Event::TogglePlay => self.playing = !self.playing,
            Event::Tick(seconds) => {
                if self.playing {
                    self.time = (self.time + seconds.clamp(0.0, MAX_TICK)) % TIME_RANGE;
                    self.dirty = true;
                }
            }
            Event::Toggle(control) => {
                let notice = self.switches.toggle(control);
                if matches!(control, Control::Mipmaps | Control::Anisotropy) {
                    self.notice = notice;
                }
                self.dirty = true;
                self.reask_inspector_view();
            }
            Event::ShowView(view) => {
                if self.switches.view != view {
                    self.switches.view = view;
                    self.dirty = true;
                    self.reask_inspector_view();
                }
            }
            Event::Msaa(on) => {
                self.dirty |= self.msaa != on;
                self.msaa = on;
            }
            Event::Resize(size) => {
                let size = size.map(|s| s.max(1));
                if self.size != size {
                    self.size = size;
                    self.dirty = true;
                }
            }
            Event::Turn { dx, dy } => {
                self.camera.drag(dx, dy);
                self.dirty = true;
            }
            Event::Fly { forward, right, up, seconds } => {
                let step = FLY_SPEED * seconds.clamp(0.0, MAX_TICK);
                if forward != 0.0 || right != 0.0 || up != 0.0 {
                    self.camera.fly(forward * step, right * step, up * step);
                    self.dirty = true;
                }
            }
            Event::ResetCamera => {
                self.camera.reset();
                self.dirty = true;
            }
            Event::Tune(parameter, value) => {
                if self.lab().parameters().contains(&parameter) && value.is_finite() {
                    match parameter {
                        // The switches hold the texture's filtering (M and I set it too).
                        Parameter::Anisotropy => {
                            let anisotropy = parameter.range().clamp(value) as u16;
                            self.notice = self.switches.set_sampling(Sampling { anisotropy, ..self.switches.sampling });
                        }
                        // P is the filter's on and off (hard compare is PCF off); the kernel
                        // PCF runs is a parameter.
                        Parameter::ShadowFilter => {
                            let filter = parameter.range().clamp(value);
                            self.switches.pcf = filter >= 1.0;
                            if self.switches.pcf {
                                self.tuning.set(parameter, filter);
                            }
                        }
                        _ => self.tuning.set(parameter, value),
                    }
                    self.dirty = true;
                    self.reask_inspector_view();
                }
            }
            Event::ResetParameters => {
                self.dirty = true;
                self.tuning = Tuning::default();
                if self.lab().parameters().contains(&Parameter::ShadowFilter) {
                    self.switches.pcf = self.scene().shadow().is_some_and(|s| s.pcf);
                }
                let own = self.scene().texture.as_ref().map_or(1, |t| t.sampling.anisotropy);
                self.switches.sampling.anisotropy = if self.switches.sampling.mipmaps { own } else { 1 };
            }
            Event::SaveView => {
                let lab = self.lab();
                let number = self.saved.iter().filter(|(l, _)| *l == lab).count() + 1;
                let view = SavedView {
                    name: format!("view {number} (t = {:.2} s)", self.time),
                    camera: self.camera.clone(),
                    time: self.time,
                    tuning: self.tuning.clone(),
                    sampling: self.switches.sampling,
                    pcf: self.switches.pcf,
                };
                self.saved.push((lab, view));
                self.effects.push(Effect::KeepViews(crate::kept::to_json(&self.saved)));
            }
            Event::ViewsKept(Ok(views)) => self.saved = views,
            Event::ViewsKept(Err(why)) | Event::ViewsNotKept(why) => self.notice = Some(why),
            Event::RestoreView(index) => {
                let saved = self.saved_views().nth(index).cloned();
                if let Some(view) = saved {
                    self.camera.take_pose(&view.camera);
                    self.time = view.time;
                    self.playing = false;
                    self.tuning = view.tuning;
                    self.switches.sampling = view.sampling;
                    self.switches.pcf = view.pcf;
                    self.dirty = true;
                    self.reask_inspector_view();
                }
            }
            Event::Measure(on) => {
                self.measuring = on;
                self.ask_measurement();
            }
            Event::Inspect(pixel) => {
                let keep = self.inspector.take().filter(|i| i.pixel == pixel).and_then(|i| i.comparison);
                self.inspector = Some(Inspector { pixel, asked: 0, comparison: keep });
                self.ask_inspector();
            }
            Event::CloseInspector => self.inspector = None,
            Event::Check => {
                if !matches!(self.check, Check::Running { .. }) {
                    self.checks += 1;
                    self.check = Check::Running { id: self.checks };
                    self.effects.push(Effect::Check { id: self.checks, task: self.task().task.id.clone() });
                }
            }
            Event::JumpToView(name) => self.jump_to_view(&name),
            Event::FilesChanged => {
                // A report of code the student has since changed would mislead.
                self.check = Check::Idle;
                self.effects.push(self.compile());
            }
            Event::Compiled(Ok(reload)) => {
                self.shaders = ShaderStatus::Good { reload };
                self.stalled = None;
                self.dirty = true;
                self.check_after_frame = true;
            }
            Event::Compiled(Err(diagnostics)) => {
                self.shaders = ShaderStatus::Broken(diagnostics);
                // Drawn anew with the last good shaders: the pictures on screen are then those
                // of the latest compile's outcome, which is what a script waiting on the page
                // reads (its draw after the compile).
                self.dirty = true;
                let lab = self.lab();
                for t in self.tasks.iter().filter(|t| t.lab() == lab) {
                    self.live.insert(t.task.id.clone(), TaskStatus::CompileError);
                }
            }
            Event::Drawn { frame, student, reference, whole } => {
                if frame == self.frame {
                    self.in_flight = false;
                }
                if whole {
                    self.on_screen = Some(OnScreen { frame, student, reference });
                    self.ask_measurement();
                    // The camera rests on a new picture: the pinned pixel's values follow it.
                    if self.inspector.as_ref().is_some_and(|i| i.asked != frame) && frame == self.frame {
                        self.ask_inspector();
                    }
                }
                self.notice = None;
                if std::mem::take(&mut self.check_after_frame) {
                    self.check_lab();
                }
            }
            Event::DrawFailed(message) => {
                self.in_flight = false;
                self.notice = Some(message);
                if std::mem::take(&mut self.check_after_frame) {
                    self.check_lab();
                }
            }
            Event::Difference { frame, flip_mean } => self.difference = Some((frame, flip_mean)),
            Event::Measured { frame, result } => {
                if self.measure_asked == Some(frame) {
                    self.measurement = Some((frame, result));
                }
            }
            Event::Inspected { pixel, comparison } => {
                if let Some(inspector) = &mut self.inspector
                    && inspector.pixel == pixel
                {
                    inspector.comparison = Some(comparison);
                }
            }
            Event::Checked { id, result } => {
                if matches!(self.check, Check::Running { id: running } if running == id) {
                    self.check = Check::Done(result);
                }
            }
            Event::LabChecked(reports) => {
                for r in reports {
                    let status = match r.verdict() {
                        Verdict::Pass => TaskStatus::Passing,
                        Verdict::Fail => TaskStatus::Failing,
                        Verdict::Error => TaskStatus::CompileError,
                    };
                    // Only answers to the latest request count; a compile error seen since stays.
                    if self.live.get(&r.id) == Some(&TaskStatus::Checking) {
                        self.live.insert(r.id, status);
                    }
                }
            }
            Event::Stalled { doing, seconds } => {
                self.in_flight = false;
                if matches!(self.check, Check::Running { .. }) {
                    self.check = Check::Idle;
                }
                self.dirty = true;
                self.stalled = Some(format!(
                    "Stopped waiting after {seconds:.1} s of {doing}: does a loop in your shader run for very long? \
                     Your picture is paused until your next save."
                ));
            }
            Event::CheckerStalled => {
                for status in self.live.values_mut().filter(|s| **s == TaskStatus::Checking) {
                    *status = TaskStatus::TooSlow;
                }
            }
            Event::DeviceLost(why) => {
                self.recovered = Some(format!("The graphics device was lost ({why}); a new one took over."));
            }
        }
    }

    fn select(&mut self, index: usize, first: bool) {
        let lab_changed = first || self.tasks[index].lab() != self.lab();
        self.selected = index;
        self.view_scene = None;
        let task = &self.tasks[index];
        self.camera = FlyCamera::from_scene(&task.scene.camera);
        self.switches.sampling = task.scene.texture.as_ref().map(|t| t.sampling).unwrap_or_default();
        self.switches.pcf = task.task.pcf;
        let depth_map_task = task.task.outputs.iter().all(|o| *o == Output::DepthMap);
        self.switches.view = if depth_map_task { View::DepthMap } else { View::Final };
        self.check = Check::Idle;
        self.dirty = true;
        if lab_changed {
            self.shaders = ShaderStatus::Loading;
            self.inspector = None;
            self.tuning = Tuning::default();
            self.measurement = None;
            self.measure_asked = None;
            self.effects.push(self.compile());
        }
        self.reask_inspector_view();
    }

    fn set_compare(&mut self, mode: CompareMode) {
        self.compare = mode;
        let shown = mode.shown(self.wipe, self.size[0]);
        let on_screen = self.on_screen.filter(|s| s.frame == self.frame);
        let lacking = (shown.student() && !on_screen.is_some_and(|s| s.student))
            || (shown.reference() && !on_screen.is_some_and(|s| s.reference));
        self.dirty |= lacking;
    }

    fn jump_to_view(&mut self, name: &str) {
        let task = self.task();
        let views = task.task.views.public.iter().chain(&task.task.views.hidden);
        let Some(spec) = views.into_iter().find(|v| v.name == name).cloned() else { return };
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
        // The view as it was judged: with the scene's own numbers.
        self.tuning = Tuning::default();
        // Yours beside the reference's; drawn anew anyway, for the view's own settings.
        self.compare = CompareMode::SideBySide;
        self.dirty = true;
        self.reask_inspector_view();
    }

    /// Asks for the measurement of the picture on screen, when measuring a lab with a truth to
    /// measure against ([`Truth::of`]), the picture is the latest asked for with nothing changed since (the camera rests), and
    /// it was not asked for yet.
    fn ask_measurement(&mut self) {
        let resting = self.on_screen() == Some(self.frame) && !self.dirty;
        if self.measuring && resting && Truth::of(self.lab()).is_some() && self.measure_asked != Some(self.frame) {
            self.measure_asked = Some(self.frame);
            self.effects.push(Effect::Measure(self.current_frame()));
        }
    }

    /// Grades the open lab's tasks on their public views, for the live verdicts.
    fn check_lab(&mut self) {
        let lab = self.lab();
        for t in self.tasks.iter().filter(|t| t.lab() == lab) {
            self.live.insert(t.task.id.clone(), TaskStatus::Checking);
        }
        self.effects.push(Effect::CheckLab { lab });
    }

    /// Compiling the open lab's files, its task's scene first.
    fn compile(&self) -> Effect {
        Effect::Compile { lab: self.lab(), scene: self.task().task.scene.clone() }
    }

    /// The depth map is the light's picture: the inspector says so at once. Other changes of
    /// the view are asked about once their pictures arrive (see [`Event::Drawn`]).
    fn reask_inspector_view(&mut self) {
        if self.switches.view == View::DepthMap {
            self.ask_inspector();
        }
    }

    /// Asks for the pinned pixel's values in the pictures the settings ask for now.
    fn ask_inspector(&mut self) {
        let (frame, size) = (self.current_frame(), self.size);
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
        inspector.asked = frame.id;
        self.effects.push(Effect::Inspect { pixel: inspector.pixel, frame });
    }

    /// What the settings ask the renderer for now, as the latest frame's id.
    fn current_frame(&self) -> Frame {
        let scene = self.scene();
        let mut request = RenderRequest::new(scene, self.size[0], self.size[1], self.time);
        request.msaa = if self.msaa { Msaa::X4 } else { Msaa::Off };
        // The scene's own camera where the fly camera stands where it does: a picture of the
        // scene as its file says, the grader's and the reference's.
        request.camera =
            (self.camera != FlyCamera::from_scene(&scene.camera)).then(|| self.camera.to_camera(&scene.camera));
        self.switches.apply(self.lab(), &mut request);
        request.tuning = self.tuning.clone();
        let scene_file = self.view_scene.clone().unwrap_or_else(|| self.task().task.scene.clone());
        Frame { id: self.frame, scene: scene_file, request, shown: self.compare.shown(self.wipe, self.size[0]) }
    }

    pub fn tasks(&self) -> &[LoadedTask] {
        &self.tasks
    }

    pub fn task(&self) -> &LoadedTask {
        &self.tasks[self.selected]
    }

    pub fn lab(&self) -> Lab {
        self.task().lab()
    }

    /// The labs the tasks belong to, in the order of [`Lab::ALL`].
    pub fn labs(&self) -> Vec<Lab> {
        Lab::ALL.iter().copied().filter(|lab| self.tasks.iter().any(|t| t.lab() == *lab)).collect()
    }

    /// The scene shown: the task's, or the one of the view Check jumped to.
    pub fn scene(&self) -> &Scene {
        let task = self.task();
        self.view_scene.as_ref().and_then(|path| task.view_scenes.get(path)).unwrap_or(&task.scene)
    }

    pub fn compare(&self) -> CompareMode {
        self.compare
    }

    pub fn wipe(&self) -> f32 {
        self.wipe
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn playing(&self) -> bool {
        self.playing
    }

    pub fn switches(&self) -> &Switches {
        &self.switches
    }

    /// The open lab's saved views, in the order they were saved.
    pub fn saved_views(&self) -> impl Iterator<Item = &SavedView> {
        let lab = self.lab();
        self.saved.iter().filter(move |(l, _)| *l == lab).map(|(_, view)| view)
    }

    /// Whether the pictures the camera rests on are measured against exact visibility.
    pub fn measuring(&self) -> bool {
        self.measuring
    }

    /// The last measurement that came: the frame it is of, and whether that is the picture
    /// on screen (a newer one is on its way otherwise).
    pub fn measurement(&self) -> Option<(u64, &MeasureResult, bool)> {
        let (frame, result) = self.measurement.as_ref()?;
        Some((*frame, result, self.on_screen() == Some(*frame) && !self.dirty))
    }

    /// Whether a parameter is drawn with another value than the scene's own (what a reset
    /// undoes).
    pub fn tuned(&self) -> bool {
        let own = self.scene().texture.as_ref().map(|t| t.sampling.anisotropy);
        let anisotropy = self.switches.sampling.anisotropy;
        !self.tuning.is_empty() || (self.switches.sampling.mipmaps && own.is_some_and(|own| own != anisotropy))
    }

    /// The parameters the student chose (the others are the scene's).
    pub fn tuning(&self) -> &Tuning {
        &self.tuning
    }

    /// The value `parameter` is drawn with: the student's choice, or the scene's own; `None`
    /// where the scene has no such number.
    pub fn parameter(&self, parameter: Parameter) -> Option<f64> {
        match parameter {
            Parameter::Anisotropy => Some(f64::from(self.switches.sampling.anisotropy)),
            // Off with P; on, the kernel chosen, or the scene's (the lab's own 3x3 where the
            // scene has PCF off).
            Parameter::ShadowFilter => {
                let kernel = self.tuning.get(parameter).or_else(|| parameter.get(self.scene()))?;
                Some(if !self.switches.pcf {
                    0.0
                } else if kernel >= 1.0 {
                    kernel
                } else {
                    2.0
                })
            }
            _ => self.tuning.get(parameter).or_else(|| parameter.get(self.scene())),
        }
    }

    pub fn msaa(&self) -> bool {
        self.msaa
    }

    pub fn camera(&self) -> &FlyCamera {
        &self.camera
    }

    /// The views the lab can show: the final image first.
    pub fn views(&self) -> Vec<View> {
        std::iter::once(View::Final).chain(self.lab().spec().views.iter().map(|v| v.view)).collect()
    }

    pub fn shaders(&self) -> &ShaderStatus {
        &self.shaders
    }

    /// A task's live verdict, once it has one.
    pub fn live(&self, task: &str) -> Option<TaskStatus> {
        self.live.get(task).copied()
    }

    pub fn check(&self) -> &Check {
        &self.check
    }

    /// Check's report, once it has come.
    pub fn report(&self) -> Option<&Result<Box<TaskReport>, String>> {
        match &self.check {
            Check::Done(result) => Some(result),
            _ => None,
        }
    }

    pub fn inspector(&self) -> Option<&Inspector> {
        self.inspector.as_ref()
    }

    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    pub fn stalled(&self) -> Option<&str> {
        self.stalled.as_deref()
    }

    pub fn recovered(&self) -> Option<&str> {
        self.recovered.as_deref()
    }

    /// The pictures' size in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The latest frame asked for (0 before the first).
    pub fn frame(&self) -> u64 {
        self.frame
    }

    /// The frame whose whole pictures are on screen.
    pub fn on_screen(&self) -> Option<u64> {
        self.on_screen.map(|s| s.frame)
    }

    /// FLIP mean of the student's pictures against the reference's, once it has arrived.
    pub fn flip_mean(&self) -> Option<f32> {
        self.difference.map(|(_, mean)| mean)
    }

    /// The pictures on screen are the ones the settings ask for: nothing changed since the
    /// latest frame was asked for, and its pictures and difference have arrived.
    pub fn settled(&self) -> bool {
        !self.dirty
            && !self.in_flight
            && self.on_screen() == Some(self.frame)
            && self.difference.is_some_and(|(frame, _)| frame == self.frame)
    }

    /// A frame is being drawn, or one is due: the platform should keep its loop running.
    pub fn busy(&self) -> bool {
        self.in_flight || self.dirty || self.playing
    }
}

#[cfg(test)]
mod tests;
