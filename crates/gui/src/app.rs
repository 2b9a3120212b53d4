//! The workbench: task panel, live viewport with the lab's controls, compare views, shader
//! diagnostics, check button and timings.

use crate::camera::FlyCamera;
use crate::watcher::{self, Watcher};
use crate::worker::{Activity, Command, Event, Images, Job, Worker};
use egui::{Color32, Key, RichText, TextureHandle, TextureOptions};
use shadelab_grade::manifest::{LoadedTask, load_tasks};
use shadelab_grade::report::{TaskReport, Verdict};
use shadelab_render::scene::{InvalidSampling, Sampling};
use shadelab_render::shader::Diagnostic;
use shadelab_render::{Control, Lab, Msaa, RenderRequest, View};
use std::path::PathBuf;
use std::time::Duration;

/// Units per second of the W/A/S/D/E/Q keys, as in the original lab.
const FLY_SPEED: f64 = 50.0;
/// The longest light animation of the labs: the shadow lab's orbit, 360° at 50°/s.
const TIME_RANGE: f64 = 7.2;
/// Rendering is on the CPU here: cap the viewport's pixel count.
const MAX_RENDER_SIZE: [u32; 2] = [720, 540];
/// How long a compile or a frame may take before the watchdog gives up on it: a frame takes
/// 10–60 ms here and a first compile up to a second, so 5 s means a shader that loops for
/// very long. Grading takes longer, so checks get ten times as much.
pub const WATCHDOG: Duration = Duration::from_secs(5);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareMode {
    Student,
    Reference,
    SideBySide,
    /// The student's picture left of a draggable line, the reference's right of it.
    Wipe,
    /// FLIP heat map of the two.
    Difference,
}

impl CompareMode {
    pub const ALL: [CompareMode; 5] = [
        CompareMode::Student,
        CompareMode::Reference,
        CompareMode::SideBySide,
        CompareMode::Wipe,
        CompareMode::Difference,
    ];

    pub fn label(self) -> &'static str {
        match self {
            CompareMode::Student => "Yours",
            CompareMode::Reference => "Reference",
            CompareMode::SideBySide => "Side by side",
            CompareMode::Wipe => "Wipe",
            CompareMode::Difference => "Difference",
        }
    }
}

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

impl TaskStatus {
    fn badge(self) -> (&'static str, Color32) {
        match self {
            TaskStatus::Checking => ("...", Color32::GRAY),
            TaskStatus::CompileError => ("error", Color32::from_rgb(230, 140, 0)),
            TaskStatus::Failing => ("fail", Color32::from_rgb(210, 60, 60)),
            TaskStatus::Passing => ("pass", Color32::from_rgb(40, 170, 70)),
            TaskStatus::TooSlow => ("slow", Color32::from_rgb(230, 140, 0)),
        }
    }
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
    options: Options,
    tasks: Vec<LoadedTask>,
    selected: usize,
    pub compare: CompareMode,
    wipe: f32,
    pub time: f64,
    pub playing: bool,
    pub pcf: bool,
    pub depth_map: bool,
    pub sampling: Sampling,
    pub msaa: bool,
    pub mip_debug: bool,
    /// Frame, reload and difference figures in the toolbar (off for reproducible snapshots).
    pub readouts: bool,
    camera: FlyCamera,
    pub status: ShaderStatus,
    /// A message for the user (an invalid switch combination, a failed render).
    pub notice: Option<String>,
    /// Set when the watchdog gave up on a command; cleared by the next good compile.
    pub stalled: Option<String>,
    /// Set when the device was lost and replaced.
    pub recovered: Option<String>,
    pub check: Option<Result<TaskReport, String>>,
    checking: bool,
    worker: Worker,
    /// A second worker, with its own device, that grades the lab's tasks after every
    /// reload, so the task panel's status never holds up the view.
    checker: Worker,
    /// Per task id: its verdict on the public views after the last reload.
    pub task_status: std::collections::HashMap<String, TaskStatus>,
    _watcher: Option<Watcher>,
    textures: Option<[TextureHandle; 3]>,
    last_frame: Option<Images>,
    job_id: u64,
    /// Pixels of the pictures the worker renders, following the viewport's size.
    render_size: [u32; 2],
    in_flight: bool,
    dirty: bool,
    markdown: egui_commonmark::CommonMarkCache,
    /// The selected task's instructions, read when it is selected.
    instructions: String,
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
            pcf: false,
            depth_map: false,
            sampling: Sampling::default(),
            msaa: true,
            mip_debug: false,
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
            job_id: 0,
            render_size: [480, 360],
            in_flight: false,
            dirty: true,
            markdown: Default::default(),
            instructions: String::new(),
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
    /// the last request, and its frame has arrived.
    pub fn settled(&self) -> bool {
        !self.dirty && !self.in_flight && self.frame_id() == Some(self.job_id)
    }

    /// Whether a rendered frame is on screen (and which request made it).
    pub fn frame_id(&self) -> Option<u64> {
        self.last_frame.as_ref().map(|f| f.job)
    }

    /// The student's picture as last shown.
    pub fn student_image(&self) -> Option<&image::RgbaImage> {
        self.last_frame.as_ref().map(|f| &f.student)
    }

    /// The reference's picture as last shown.
    pub fn reference_image(&self) -> Option<&image::RgbaImage> {
        self.last_frame.as_ref().map(|f| &f.reference)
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
        self.camera = FlyCamera::from_scene(&self.task().scene.camera);
        self.sampling = self.task().scene.texture.as_ref().map(|t| t.sampling).unwrap_or_default();
        self.pcf = self.task().task.pcf;
        self.depth_map = self.task().task.outputs.iter().all(|o| *o == shadelab_grade::manifest::Output::DepthMap);
        self.check = None;
        self.dirty = true;
        if lab_changed {
            self.request_frame();
            self.worker.send(Command::Load(self.options.shaders.clone()));
        }
    }

    fn lab(&self) -> Lab {
        self.task().lab()
    }

    /// Whether `control` is on now.
    fn is_on(&self, control: Control) -> bool {
        match control {
            Control::Pcf => self.pcf,
            Control::DepthMap => self.depth_map,
            Control::Mipmaps => self.sampling.mipmaps,
            Control::Anisotropy => self.sampling.anisotropy > 1,
            Control::MipLevelColours => self.mip_debug,
        }
    }

    /// Flips `control` (its checkbox or its key).
    fn toggle(&mut self, control: Control) {
        match control {
            Control::Pcf => self.pcf = !self.pcf,
            Control::DepthMap => self.depth_map = !self.depth_map,
            Control::Mipmaps => return self.toggle_mipmaps(),
            Control::Anisotropy => return self.toggle_anisotropy(),
            Control::MipLevelColours => self.mip_debug = !self.mip_debug,
        }
        self.dirty = true;
    }

    fn request(&self, size: [u32; 2]) -> RenderRequest {
        let scene = &self.task().scene;
        let mut r = RenderRequest::new(scene, size[0], size[1], self.time);
        r.msaa = if self.msaa { Msaa::X4 } else { Msaa::Off };
        r.camera = Some(self.camera.to_camera(&scene.camera));
        let lab = self.lab();
        if lab.has_control(Control::Pcf) {
            r.pcf = Some(self.pcf);
        }
        if lab.has_control(Control::DepthMap) && self.depth_map {
            r.view = View::DepthMap;
        }
        if lab.has_control(Control::Mipmaps) || lab.has_control(Control::Anisotropy) {
            r.sampling = Some(self.sampling);
        }
        r.mip_debug = self.mip_debug && lab.has_control(Control::MipLevelColours);
        r
    }

    fn request_frame(&mut self) {
        self.job_id += 1;
        let size = self.render_size;
        let job = Job {
            id: self.job_id,
            scene_path: self.options.root.join("tasks").join(&self.task().task.scene),
            request: self.request(size),
        };
        self.worker.send(Command::Render(job));
        self.in_flight = true;
        self.dirty = false;
    }

    /// Grades the current lab's tasks on their public views, on the checker.
    fn check_lab(&mut self) {
        let lab = self.lab();
        for t in self.tasks.iter().filter(|t| t.lab() == lab) {
            self.task_status.insert(t.task.id.clone(), TaskStatus::Checking);
        }
        self.checker.send(Command::CheckLab { lab, shaders: self.options.shaders.clone() });
    }

    /// Applies the workers' news.
    fn receive(&mut self, ctx: &egui::Context) {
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
                    self.check_lab();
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
                    let upload = |name: &str, image: &image::RgbaImage| {
                        let size = [image.width() as usize, image.height() as usize];
                        (name.to_owned(), egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw()))
                    };
                    let images_in = [
                        upload("student", &images.student),
                        upload("reference", &images.reference),
                        upload("diff", &images.diff),
                    ];
                    match &mut self.textures {
                        Some(textures) => {
                            for (t, (_, image)) in textures.iter_mut().zip(images_in) {
                                t.set(image, TextureOptions::LINEAR);
                            }
                        }
                        None => {
                            self.textures = Some(
                                images_in.map(|(name, image)| ctx.load_texture(name, image, TextureOptions::LINEAR)),
                            );
                        }
                    }
                    self.last_frame = Some(*images);
                    self.notice = None;
                }
                Event::Checked(result) => {
                    self.checking = false;
                    self.check = Some(result.map(|r| *r));
                }
                Event::Failed(message) => {
                    self.in_flight = false;
                    self.notice = Some(message);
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
    fn watchdog(&mut self) {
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

    fn keyboard(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let controls = self.lab().spec().controls;
        let (dt, keys, toggled) = ctx.input(|i| {
            let held = |k| i.key_down(k);
            let axis = |plus, minus| f64::from(u8::from(held(plus))) - f64::from(u8::from(held(minus)));
            let pressed = [Key::R, Key::Space].map(|k| i.key_pressed(k));
            let toggled: Vec<Control> = controls
                .iter()
                .copied()
                .filter(|c| c.key().and_then(Key::from_name).is_some_and(|k| i.key_pressed(k)))
                .collect();
            (
                f64::from(i.stable_dt).min(0.1),
                (axis(Key::W, Key::S), axis(Key::D, Key::A), axis(Key::E, Key::Q), pressed),
                toggled,
            )
        });
        let (forward, right, up, [r, space]) = keys;
        if forward != 0.0 || right != 0.0 || up != 0.0 {
            self.camera.fly(forward * FLY_SPEED * dt, right * FLY_SPEED * dt, up * FLY_SPEED * dt);
            self.dirty = true;
            ctx.request_repaint();
        }
        for control in toggled {
            self.toggle(control);
        }
        if r {
            self.camera.reset();
            self.dirty = true;
        }
        if space {
            self.playing = !self.playing;
        }
    }

    /// The lab's M key: trilinear mipmapping or level 0 only.
    pub fn toggle_mipmaps(&mut self) {
        let next = Sampling { mipmaps: !self.sampling.mipmaps, ..self.sampling };
        self.set_sampling(next);
    }

    /// The lab's I key: anisotropy 16 or 1.
    pub fn toggle_anisotropy(&mut self) {
        let next = Sampling { anisotropy: if self.sampling.anisotropy > 1 { 1 } else { 16 }, ..self.sampling };
        self.set_sampling(next);
    }

    fn set_sampling(&mut self, next: Sampling) {
        match next.validate() {
            Ok(()) => {
                self.sampling = next;
                self.notice = None;
                self.dirty = true;
            }
            // Anisotropy off first when mipmaps go off; otherwise say why not.
            Err(InvalidSampling::AnisotropyWithoutMipmaps(_)) if !next.mipmaps => {
                self.sampling = Sampling { mipmaps: false, anisotropy: 1 };
                self.notice =
                    Some("mipmapping off: anisotropic filtering switched off too (it needs all filters linear)".into());
                self.dirty = true;
            }
            Err(e) => self.notice = Some(e.to_string()),
        }
    }

    /// The whole window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.receive(&ctx);
        self.watchdog();
        self.keyboard(&ctx);
        if self.playing {
            self.time = (self.time + f64::from(ctx.input(|i| i.stable_dt).min(0.1))) % TIME_RANGE;
            self.dirty = true;
        }

        egui::Panel::left("tasks").resizable(true).default_size(300.0).show(ui, |ui| self.task_panel(ui));
        egui::Panel::top("controls").show(ui, |ui| self.controls(ui));
        egui::Panel::bottom("diagnostics").show(ui, |ui| self.diagnostics_panel(ui));
        egui::CentralPanel::default().show(ui, |ui| self.viewport(ui));

        if self.dirty && !self.in_flight {
            self.request_frame();
        }
        if self.playing || self.in_flight {
            ctx.request_repaint();
        }
        if self.worker.busy().is_some() || self.checker.busy().is_some() {
            // Keep the watchdog looking while a worker is busy.
            ctx.request_repaint_after(Duration::from_millis(250));
        }
    }

    fn task_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Tasks");
        let mut clicked = None;
        for (i, t) in self.tasks.iter().enumerate() {
            ui.horizontal(|ui| {
                let (text, colour) = self.task_status.get(&t.task.id).map_or(("", Color32::GRAY), |s| s.badge());
                ui.label(RichText::new(format!("{text:>5}")).monospace().color(colour));
                if ui.selectable_label(i == self.selected, format!("{} {}", t.task.id, t.task.title)).clicked() {
                    clicked = Some(i);
                }
            });
        }
        if let Some(i) = clicked
            && i != self.selected
        {
            self.select(i);
        }
        ui.separator();
        egui::ScrollArea::vertical().show(ui, |ui| {
            egui_commonmark::CommonMarkViewer::new().show(ui, &mut self.markdown, &self.instructions);
            ui.separator();
            self.check_section(ui);
        });
    }

    fn check_section(&mut self, ui: &mut egui::Ui) {
        let button = ui.add_enabled(!self.checking, egui::Button::new("Check (public views)"));
        if button.clicked() {
            self.checking = true;
            self.worker
                .send(Command::Check { task: self.task().task.id.clone(), shaders: self.options.shaders.clone() });
        }
        if self.checking {
            ui.label("checking…");
        }
        match &self.check {
            Some(Ok(report)) => {
                let (text, colour) = if report.passed {
                    ("PASS", Color32::from_rgb(40, 160, 60))
                } else {
                    ("FAIL", Color32::from_rgb(200, 50, 50))
                };
                ui.label(RichText::new(format!("{text} — score {:.2}", report.score)).color(colour).strong());
                for e in report.error.iter().chain(&report.diagnostics) {
                    ui.label(RichText::new(e).monospace());
                }
                for v in report.views.iter().filter(|v| !v.isolated.passed) {
                    ui.label(format!("{} ({}): {}", v.view, v.output, v.feedback.as_deref().unwrap_or("differs")));
                }
                for line in report.hint_lines() {
                    ui.label(RichText::new(line).italics());
                }
            }
            Some(Err(e)) => {
                ui.colored_label(Color32::RED, e);
            }
            None => {}
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            for mode in CompareMode::ALL {
                ui.selectable_value(&mut self.compare, mode, mode.label());
            }
            ui.separator();
            if ui.button(if self.playing { "Pause" } else { "Play" }).clicked() {
                self.playing = !self.playing;
            }
            if ui.add(egui::Slider::new(&mut self.time, 0.0..=TIME_RANGE).text("t (s)")).changed() {
                self.dirty = true;
            }
            ui.separator();
            self.dirty |= ui.checkbox(&mut self.msaa, "MSAA 4x").changed();
            for &control in self.lab().spec().controls {
                let mut on = self.is_on(control);
                if ui.checkbox(&mut on, control.label()).changed() {
                    self.toggle(control);
                }
            }
        });
        ui.horizontal(|ui| {
            if !self.readouts {
                return;
            }
            if let Some(f) = &self.last_frame {
                ui.label(format!("frame {:.1} ms", f.student_time.as_secs_f64() * 1e3));
                ui.label(format!("FLIP mean vs reference {:.4}", f.flip_mean));
            }
            if let ShaderStatus::Good { reload } = &self.status
                && !reload.is_zero()
            {
                ui.label(format!("reload {:.1} ms", reload.as_secs_f64() * 1e3));
            }
            ui.label(format!("shaders: {}", self.options.shaders.join(self.lab().name()).display()));
        });
        if let Some(notice) = &self.notice {
            ui.colored_label(Color32::from_rgb(200, 120, 0), notice);
        }
    }

    fn diagnostics_panel(&mut self, ui: &mut egui::Ui) {
        for message in [&self.stalled, &self.recovered].into_iter().flatten() {
            ui.colored_label(Color32::from_rgb(230, 140, 0), RichText::new(message).strong());
        }
        match &self.status {
            ShaderStatus::Broken(diagnostics) => {
                ui.colored_label(
                    Color32::from_rgb(220, 60, 60),
                    RichText::new("Your shader has errors: showing the last good shader").strong(),
                );
                egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
                    for d in diagnostics.clone() {
                        ui.horizontal(|ui| {
                            if ui.button("open").on_hover_text("open in $EDITOR (or copy file:line)").clicked() {
                                open_in_editor(ui.ctx(), &d);
                            }
                            ui.label(RichText::new(d.to_string()).monospace());
                        });
                        ui.label(RichText::new(&d.rendered).monospace());
                    }
                });
            }
            ShaderStatus::Loading => {
                ui.label("compiling shaders…");
            }
            ShaderStatus::Good { .. } => {
                ui.label(RichText::new("Shaders compile").color(Color32::from_rgb(40, 160, 60)));
            }
        }
    }

    fn viewport(&mut self, ui: &mut egui::Ui) {
        let available = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let halves = if self.compare == CompareMode::SideBySide { 2.0 } else { 1.0 };
        let wanted = [
            ((available.x / halves * ppp) as u32).clamp(16, MAX_RENDER_SIZE[0]),
            ((available.y * ppp) as u32).clamp(16, MAX_RENDER_SIZE[1]),
        ];
        if self.render_size != wanted {
            self.render_size = wanted;
            self.dirty = true;
        }
        let Some(textures) = &self.textures else {
            ui.centered_and_justified(|ui| ui.label("rendering…"));
            return;
        };
        let [student, reference, diff] = textures;
        let size = egui::vec2(wanted[0] as f32, wanted[1] as f32) / ppp;
        let response = match self.compare {
            CompareMode::Student => {
                ui.add(egui::Image::new(student).fit_to_exact_size(size).sense(egui::Sense::drag()))
            }
            CompareMode::Reference => {
                ui.add(egui::Image::new(reference).fit_to_exact_size(size).sense(egui::Sense::drag()))
            }
            CompareMode::Difference => {
                ui.add(egui::Image::new(diff).fit_to_exact_size(size).sense(egui::Sense::drag()))
            }
            CompareMode::SideBySide => {
                ui.horizontal(|ui| {
                    ui.spacing_mut().item_spacing.x = 0.0;
                    let a = ui.add(egui::Image::new(student).fit_to_exact_size(size).sense(egui::Sense::drag()));
                    let b = ui.add(egui::Image::new(reference).fit_to_exact_size(size).sense(egui::Sense::drag()));
                    a.union(b)
                })
                .inner
            }
            CompareMode::Wipe => {
                let (rect, response) = ui.allocate_exact_size(size, egui::Sense::drag());
                let split = rect.left() + rect.width() * self.wipe;
                let uv_split = self.wipe;
                let painter = ui.painter();
                let left = egui::Rect::from_min_max(rect.min, egui::pos2(split, rect.bottom()));
                let right = egui::Rect::from_min_max(egui::pos2(split, rect.top()), rect.max);
                painter.image(
                    student.id(),
                    left,
                    egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(uv_split, 1.0)),
                    Color32::WHITE,
                );
                painter.image(
                    reference.id(),
                    right,
                    egui::Rect::from_min_max(egui::pos2(uv_split, 0.0), egui::pos2(1.0, 1.0)),
                    Color32::WHITE,
                );
                painter.vline(split, rect.y_range(), egui::Stroke::new(2.0, Color32::YELLOW));
                // Dragging near the line moves it; elsewhere it turns the camera.
                if let Some(pos) = response.interact_pointer_pos()
                    && (pos.x - split).abs() < 12.0
                {
                    self.wipe = ((pos.x - rect.left()) / rect.width()).clamp(0.0, 1.0);
                    return;
                }
                response
            }
        };
        if response.dragged() {
            let d = response.drag_delta() * ppp;
            self.camera.drag(f64::from(d.x), f64::from(d.y));
            self.dirty = true;
        }
    }
}

/// Opens the file at the line in `$VISUAL`/`$EDITOR` (`vim +12 file`, `code -g file:12:3`), or
/// copies `file:line:col` to the clipboard when no editor is set.
fn open_in_editor(ctx: &egui::Context, d: &Diagnostic) {
    let location = format!("{}:{}:{}", d.path.display(), d.line, d.column);
    let editor = std::env::var("VISUAL").or_else(|_| std::env::var("EDITOR")).ok().filter(|e| !e.trim().is_empty());
    let Some(editor) = editor else {
        ctx.copy_text(location);
        return;
    };
    let mut parts = editor.split_whitespace();
    let program = parts.next().unwrap_or_default().to_owned();
    let mut command = std::process::Command::new(&program);
    command.args(parts);
    if program.ends_with("code") || program.ends_with("codium") {
        command.arg("-g").arg(&location);
    } else {
        command.arg(format!("+{}", d.line)).arg(&d.path);
    }
    if let Err(e) = command.spawn() {
        log::warn!("cannot start {editor}: {e}");
        ctx.copy_text(location);
    }
}
