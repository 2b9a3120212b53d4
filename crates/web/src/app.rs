//! The page's app: the bundle's labs, each with its tasks and instructions, the student's files
//! in the editor, and the student's picture beside the reference's, both drawn on the
//! browser's device and shown where they were drawn.
//!
//! What the native workbench does on threads happens here in the event loop: an edit is
//! compiled once the text has rested for [`SETTLE`], pictures are drawn only when something
//! they show changed, and nothing waits on the GPU.

use crate::bench::Bench;
use crate::bundle::Bundle;
use crate::check::{self, Checker};
use crate::editor::{self, Mark};
use crate::status::{self, Status};
use crate::storage;
use crate::transfer;
use crate::url;
use eframe::egui_wgpu::{self, wgpu};
use shadelab_grade::manifest::LoadedTask;
use shadelab_grade::reference::Reference;
use shadelab_grade::report::TaskReport;
use shadelab_render::inspect::Comparison;
use shadelab_render::shader::{Diagnostic, ShaderSet};
use shadelab_render::target::PendingImage;
use shadelab_render::{CompareMode, Control, Gpu, Lab, PendingReading, RenderRequest, Renderer, Scene, Switches, View};
use shadelab_widgets as widgets;
use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use web_time::{Duration, Instant};

/// How long the text must rest after a keystroke before it is compiled and drawn.
pub const SETTLE: Duration = Duration::from_millis(300);
/// The pictures' size: what SwiftShader, a CPU, draws at an interactive rate.
const PICTURE: [u32; 2] = [480, 360];
/// The animation's length and where it starts, as in the native workbench: at 2 s the light
/// is in front of the figure and its shadow falls on the floor.
const TIME_RANGE: f64 = 7.2;
const START_TIME: f64 = 2.0;

/// The bundle, once it has arrived.
type Arrival = Rc<RefCell<Option<Result<Bundle, String>>>>;

pub struct WebWorkbench {
    render_state: Option<egui_wgpu::RenderState>,
    state: State,
    status: Status,
}

enum State {
    Loading(Arrival),
    Failed(String),
    Ready(Box<Session>),
}

struct Session {
    bundle: Bundle,
    reference: Reference,
    labs: Vec<Lab>,
    tasks: Vec<LoadedTask>,
    lab: LabSession,
    compare: CompareMode,
    /// Files picked for upload, as they arrive.
    picked: transfer::Picked,
    /// What the last download or upload did.
    notice: Option<String>,
    /// The frame benchmark, when the page was opened with `?bench`.
    bench: Option<Bench>,
}

/// One lab open in the page.
struct LabSession {
    lab: Lab,
    /// The page's device (eframe's), which both renderers and the checker draw on.
    gpu: Gpu,
    scene: Scene,
    /// The lab's files as the student has them, by name.
    files: Vec<(String, String)>,
    open_file: usize,
    task: Option<String>,
    student: Renderer,
    reference: Renderer,
    /// The pictures egui shows: each renderer's own colour target, with its id in egui.
    shown: [Option<(wgpu::Texture, egui::TextureId)>; 2],
    /// Where the wipe's line is, 0 to 1 of the width.
    wipe: f32,
    /// The difference of the pictures: being read back, and the last one computed.
    difference: Difference,
    /// The pixel inspector, once a picture was clicked.
    inspector: Option<Inspection>,
    /// Errors of the last compile, or of the last frame.
    diagnostics: Vec<Diagnostic>,
    /// A frame's failure that is not the student's text (the device's, say).
    frame_error: Option<String>,
    /// The student's code last compiled has not been drawn yet: its first frame is watched
    /// (see [`storage::DRAWING`]).
    first_frame: bool,
    /// The kept code's first frame never finished when the page last ran it, so it is not
    /// drawn until the student changes it.
    abandoned: bool,
    edited_at: Option<Instant>,
    compiles: u64,
    draws: u64,
    /// The compile the pictures last drawn show.
    drawn_compile: u64,
    /// The last draw whose frame the GPU has finished, the page's painting of it included.
    on_canvas: Arc<AtomicU64>,
    /// A draw whose frame (painted after this frame's UI) is not watched yet.
    unwatched: Option<u64>,
    draw_ms: f64,
    stale: bool,
    scroll_to: Option<usize>,
    last_tick: Instant,
    animate: bool,
    time: f64,
    switches: Switches,
    /// The instructions' rendered markdown.
    markdown: egui_commonmark::CommonMarkCache,
    checker: Checker,
    /// The check under way.
    checking: Option<check::Run>,
    /// The last check's reports, until the student's files change.
    reports: Vec<TaskReport>,
    /// The selected task's hint being looked for, after it failed a check.
    diagnosing: Option<check::Diagnosing>,
}

impl WebWorkbench {
    /// The app on eframe's device, fetching the bundle from `base` (relative to the page;
    /// natively, where there is no page, the bundle folder at that path).
    pub fn fetching(cc: &eframe::CreationContext<'_>, base: &'static str) -> Self {
        let arrival: Arrival = Rc::default();
        #[cfg(target_arch = "wasm32")]
        {
            let sink = Rc::clone(&arrival);
            let ctx = cc.egui_ctx.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let fetched = Bundle::fetch(base).await;
                *sink.borrow_mut() = Some(fetched);
                ctx.request_repaint();
            });
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let read = Bundle::read(Path::new(base)).map_err(|e| format!("the bundle at {base}: {e}"));
            *arrival.borrow_mut() = Some(read);
        }
        Self { render_state: cc.wgpu_render_state.clone(), state: State::Loading(arrival), status: Status::default() }
    }

    fn start(&mut self) {
        let State::Loading(arrival) = &self.state else { return };
        let Some(arrived) = arrival.borrow_mut().take() else { return };
        let Some(render_state) = &self.render_state else {
            self.state = State::Failed("this browser gave the page no WebGPU device".into());
            return;
        };
        self.state = match arrived.and_then(|bundle| Session::new(bundle, render_state)) {
            Ok(session) => {
                page::on_device_lost(&render_state.device);
                log::info!("the {} lab is ready", session.lab.lab);
                State::Ready(Box::new(session))
            }
            Err(e) => {
                log::error!("the lab cannot start: {e}");
                State::Failed(e)
            }
        };
    }
}

impl eframe::App for WebWorkbench {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.start();
        let status = &mut self.status;
        status.frames += 1;
        match &mut self.state {
            State::Loading(_) => {
                status.state = "loading";
                ui.centered_and_justified(|ui| ui.label("Loading the lab..."));
            }
            State::Failed(why) => {
                status.state = "failed";
                status.failure = Some(why.clone());
                ui.centered_and_justified(|ui| ui.label(format!("The lab cannot start: {why}")));
            }
            State::Ready(session) => {
                status.state = "ready";
                let render_state = self.render_state.as_ref().expect("a session has a device");
                session.ui(ui, render_state, status);
            }
        }
        status.publish();
    }
}

impl Session {
    fn new(bundle: Bundle, render_state: &egui_wgpu::RenderState) -> Result<Self, String> {
        let reference = bundle.reference().map_err(|e| e.to_string())?;
        let labs = bundle.labs();
        let query = url::query();
        let asked = url::param(&query, "lab").and_then(|name| labs.iter().copied().find(|l| l.name() == name));
        let first = asked.or(labs.first().copied()).ok_or("the bundle has no lab with a handout")?;
        let tasks = bundle.tasks().map_err(|e| e.to_string())?;
        let lab = LabSession::new(&bundle, &reference, &tasks, first, render_state)?;
        Ok(Self {
            bundle,
            reference,
            labs,
            tasks,
            lab,
            compare: CompareMode::SideBySide,
            picked: transfer::Picked::default(),
            notice: None,
            bench: url::param(&query, "bench").map(|_| Bench::default()),
        })
    }

    /// The whole page; what it shows goes into `status` too.
    fn ui(&mut self, ui: &mut egui::Ui, render_state: &egui_wgpu::RenderState, status: &mut Status) {
        let mut switch_to = None;
        egui::Panel::top("toolbar").show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.strong("shadelab");
                status.labs.clear();
                for &lab in &self.labs {
                    let button = ui.selectable_label(self.lab.lab == lab, lab.name());
                    status.labs.push((lab.name().to_owned(), status::rect(button.rect)));
                    if button.clicked() && self.lab.lab != lab {
                        switch_to = Some(lab);
                    }
                }
                ui.separator();
                status.compare.clear();
                for mode in CompareMode::ALL {
                    let button = ui.selectable_value(&mut self.compare, mode, mode.label());
                    status.compare.push((mode.label().to_owned(), status::rect(button.rect)));
                }
                ui.separator();
                let download =
                    ui.button("Download").on_hover_text("your files of every lab, as a zip laid out like shaders/");
                status.download_button = Some(status::rect(download.rect));
                if download.clicked() {
                    let name = "shadelab-submission.zip";
                    self.notice =
                        Some(match transfer::download(name, &transfer::submission(&self.submission_files())) {
                            Ok(()) => format!("downloaded {name}"),
                            Err(e) => e,
                        });
                }
                let upload =
                    ui.button("Upload").on_hover_text("WGSL files or a submission zip: they replace your files");
                status.upload_button = Some(status::rect(upload.rect));
                if upload.clicked() {
                    transfer::pick(self.picked.clone(), ui.ctx().clone());
                }
                if let Some(notice) = &self.notice {
                    ui.label(notice);
                }
                ui.separator();
                if ui.checkbox(&mut self.lab.animate, "animate").changed() {
                    self.lab.stale = true;
                }
                if ui.add(egui::Slider::new(&mut self.lab.time, 0.0..=TIME_RANGE).text("t (s)")).changed() {
                    self.lab.stale = true;
                }
                ui.separator();
                status.views.clear();
                let views = std::iter::once(View::Final).chain(self.lab.lab.spec().views.iter().map(|v| v.view));
                for view in views {
                    let button = ui.selectable_label(self.lab.switches.view == view, view.label());
                    if button.clicked() && self.lab.switches.view != view {
                        self.lab.switches.view = view;
                        self.lab.stale = true;
                    }
                    status.views.push((view.label().to_owned(), status::rect(button.rect)));
                }
                // The lab's other switches (the depth map is a view above).
                for &control in self.lab.lab.spec().controls.iter().filter(|&&c| c != Control::DepthMap) {
                    let mut on = self.lab.switches.is_on(control);
                    if ui.checkbox(&mut on, control.label()).changed() {
                        self.notice = self.lab.switches.toggle(control);
                        self.lab.stale = true;
                    }
                }
            });
        });
        if let Some(bench) = &mut self.bench {
            let lab = &mut self.lab;
            bench.step(&mut lab.reference, &lab.scene, lab.time, &render_state.queue);
            status.bench = Some((bench.results.clone(), bench.error.clone(), bench.done()));
            if !bench.done() {
                ui.ctx().request_repaint();
            }
        }
        let picked: Vec<_> = self.picked.borrow_mut().drain(..).collect();
        for (name, bytes) in picked {
            self.notice = Some(match transfer::unpack(&name, &bytes) {
                Ok(unpacked) => self.take_upload(&name, unpacked),
                Err(e) => e,
            });
        }
        if let Some(lab) = switch_to {
            match LabSession::new(&self.bundle, &self.reference, &self.tasks, lab, render_state) {
                Ok(session) => self.lab = session,
                Err(e) => self.lab.frame_error = Some(e),
            }
        }
        let lab = &mut self.lab;
        lab.poll_check(ui.ctx());
        egui::Panel::left("tasks").resizable(true).default_size(300.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| lab.tasks_ui(ui, &self.bundle, status));
        });
        status.pictures.clear();
        status.wipe = None;
        status.inspector_close = None;
        egui::Panel::right("pictures").resizable(true).default_size(PICTURE[0] as f32 + 16.0).show(ui, |ui| {
            lab.pictures_ui(ui, render_state, self.compare, status);
        });
        egui::CentralPanel::default().show(ui, |ui| lab.editor_ui(ui, status));
        lab.settle(ui.ctx());
        status.lab = Some(lab.lab.name().to_owned());
        status.compiles = lab.compiles;
        status.diagnostics = lab
            .diagnostics
            .iter()
            .map(|d| status::Mark { path: d.path.display().to_string(), line: d.line, message: d.message.clone() })
            .collect();
        status.frame_error = lab.frame_error.clone();
        status.abandoned = lab.abandoned;
        status.files_key = Some(lab.files_key());
        status.device_lost = lab.gpu.lost();
        status.notice = self.notice.clone();
    }
}

impl Session {
    /// Every lab's files as the student has them: the open lab's from the editor, the others'
    /// as the browser keeps them, or the handout's.
    fn submission_files(&self) -> Vec<(Lab, String, String)> {
        let mut files = Vec::new();
        for &lab in &self.labs {
            for name in lab.files() {
                let open = (lab == self.lab.lab).then(|| self.lab.files.iter().find(|(n, _)| n == name)).flatten();
                let text = match open {
                    Some((_, text)) => Some(text.clone()),
                    None => {
                        storage::load(&storage::key(lab.name(), name)).or_else(|| self.bundle.handout(lab, name).ok())
                    }
                };
                if let Some(text) = text {
                    files.push((lab, (*name).to_owned(), text));
                }
            }
        }
        files
    }

    /// Takes uploaded files as the student's: kept in the browser, and the open lab's put in
    /// the editor and compiled.
    fn take_upload(&mut self, name: &str, unpacked: transfer::Unpacked) -> String {
        let mut refused = false;
        for (lab, file, text) in &unpacked.files {
            refused |= !storage::save(&storage::key(lab.name(), file), text);
            if *lab == self.lab.lab
                && let Some((_, open)) = self.lab.files.iter_mut().find(|(n, _)| n == file)
            {
                *open = text.clone();
            }
        }
        self.lab.compile();
        let mut notice = format!("{name}: {} file(s) taken", unpacked.files.len());
        if !unpacked.skipped.is_empty() {
            notice += &format!("; not lab files: {}", unpacked.skipped.join(", "));
        }
        if refused {
            notice += "; the browser would not keep them (its storage is full or off)";
        }
        notice
    }
}

impl LabSession {
    fn new(
        bundle: &Bundle,
        reference: &Reference,
        tasks: &[LoadedTask],
        lab: Lab,
        render_state: &egui_wgpu::RenderState,
    ) -> Result<Self, String> {
        let gpu =
            Gpu::from_parts(render_state.adapter.clone(), render_state.device.clone(), render_state.queue.clone());
        let scene = bundle.scene(lab).map_err(|e| e.to_string())?;
        let assets = bundle.assets();
        let student = Renderer::new(&gpu, scene.clone(), &assets).map_err(|e| e.to_string())?;
        let mut reference_renderer = Renderer::new(&gpu, scene.clone(), &assets).map_err(|e| e.to_string())?;
        let reference_set = reference.lab(lab).map_err(|d| join(&d))?;
        reference_renderer.set_shaders(&reference_set).map_err(|d| join(&d))?;
        let lab_tasks = tasks.iter().filter(|t| t.lab() == lab).cloned().collect();
        let checker = Checker::new(&gpu, assets, lab_tasks, reference_set, reference);
        let files = lab
            .files()
            .iter()
            .map(|name| {
                let kept = storage::load(&storage::key(lab.name(), name));
                let text = kept.map_or_else(|| bundle.handout(lab, name).map_err(|e| e.to_string()), Ok)?;
                Ok(((*name).to_owned(), text))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let switches = Switches {
            sampling: scene.texture.as_ref().map(|t| t.sampling).unwrap_or_default(),
            ..Switches::default()
        };
        let mut session = Self {
            lab,
            gpu: gpu.clone(),
            scene,
            files,
            open_file: 0,
            task: None,
            student,
            reference: reference_renderer,
            shown: [None, None],
            wipe: 0.5,
            difference: Difference::default(),
            inspector: None,
            diagnostics: Vec::new(),
            frame_error: None,
            first_frame: false,
            abandoned: false,
            edited_at: None,
            compiles: 0,
            draws: 0,
            drawn_compile: 0,
            on_canvas: Arc::default(),
            unwatched: None,
            draw_ms: 0.0,
            stale: true,
            scroll_to: None,
            last_tick: Instant::now(),
            animate: false,
            time: START_TIME,
            switches,
            markdown: Default::default(),
            checker,
            checking: None,
            reports: Vec::new(),
            diagnosing: None,
        };
        if storage::load(storage::DRAWING).is_some_and(|noted| noted == session.files_key()) {
            session.abandoned = true;
            session.stale = true;
        } else {
            session.compile();
        }
        Ok(session)
    }

    /// The student's files as a shader set, named as the handout's files are.
    fn shader_set(&self) -> Result<ShaderSet, Vec<Diagnostic>> {
        let root = Path::new("shaders");
        let folder = root.join(self.lab.name());
        let files = self.files.iter().map(|(name, text)| (folder.join(name), text.as_bytes().to_vec()));
        ShaderSet::from_bytes(root, self.lab.name(), files)
    }

    /// What names the lab's files as they are now: the lab and a hash of the text (the same
    /// from one load of the page to the next, the page's code being the same).
    fn files_key(&self) -> String {
        use std::hash::{Hash, Hasher};
        let mut h = std::hash::DefaultHasher::new();
        self.files.hash(&mut h);
        format!("{}:{:016x}", self.lab.name(), h.finish())
    }

    /// Compiles the student's files; on failure the last good shaders keep drawing.
    fn compile(&mut self) {
        let result = self.shader_set().and_then(|set| self.student.set_shaders(&set));
        self.first_frame |= result.is_ok();
        self.abandoned = false;
        self.diagnostics = result.err().unwrap_or_default();
        self.compiles += 1;
        self.stale = true;
        // Verdicts of code the student has since changed would mislead: a check under way is
        // dropped with the last one's verdicts.
        self.reports.clear();
        self.checking = None;
        self.diagnosing = None;
    }

    /// Checks the lab's tasks on their public views with the student's files as they are.
    fn start_check(&mut self) {
        self.diagnosing = None;
        match self.shader_set() {
            Ok(set) => self.checking = Some(self.checker.start(&set)),
            Err(d) => self.frame_error = Some(format!("your files cannot be read: {}", join(&d))),
        }
    }

    /// Takes the check's reports once every picture has arrived; until then the page keeps
    /// drawing frames, so that the browser's callbacks run.
    fn poll_check(&mut self, ctx: &egui::Context) {
        if let Some(run) = &mut self.checking {
            match self.checker.poll(run) {
                Some(reports) => {
                    self.reports = reports;
                    self.checking = None;
                    self.diagnose_selected();
                }
                None => ctx.request_repaint_after(Duration::from_millis(16)),
            }
        }
        if let Some(diagnosing) = &mut self.diagnosing {
            match self.checker.poll_diagnosis(diagnosing) {
                Some(diagnosis) => {
                    let task = diagnosing.task().to_owned();
                    if let Some(report) = self.reports.iter_mut().find(|r| r.id == task) {
                        report.diagnosis = diagnosis;
                    }
                    self.diagnosing = None;
                    // The student may have picked another failing task meanwhile.
                    self.diagnose_selected();
                }
                None => ctx.request_repaint_after(Duration::from_millis(16)),
            }
        }
    }

    /// Starts looking for the selected task's hint, when it failed the last check (once per
    /// check: the checker forgets a task's pictures when it has looked), unless another
    /// task's is being looked for (then it follows that one).
    fn diagnose_selected(&mut self) {
        if self.diagnosing.is_some() {
            return;
        }
        // The reports are dropped with an edit, and with them the hints the last check's
        // pictures could give: those pictures are of code the student has since changed.
        let Some(task) = &self.task else { return };
        if self.reports.iter().any(|r| r.id == *task && !r.passed) {
            self.diagnosing = self.checker.diagnose(task);
        }
    }

    /// Compiles an edit once the text has rested.
    fn settle(&mut self, ctx: &egui::Context) {
        if let Some(at) = self.edited_at {
            let rested = at.elapsed();
            if rested >= SETTLE {
                self.edited_at = None;
                self.compile();
                ctx.request_repaint();
            } else {
                ctx.request_repaint_after(SETTLE - rested);
            }
        }
        if self.animate {
            ctx.request_repaint();
        }
    }

    fn tasks_ui(&mut self, ui: &mut egui::Ui, bundle: &Bundle, status: &mut Status) {
        ui.heading("Tasks");
        let tasks: Vec<LoadedTask> = self.checker.tasks().to_vec();
        status.tasks.clear();
        for task in &tasks {
            let id = &task.task.id;
            let open = self.task.as_deref() == Some(id.as_str());
            ui.horizontal(|ui| {
                let row = ui.selectable_label(open, format!("{id}  {}", task.task.title));
                status.tasks.push((id.clone(), status::rect(row.rect)));
                if row.clicked() {
                    self.task = Some(id.clone());
                    self.diagnose_selected();
                    if let Some(i) = self.files.iter().position(|(name, _)| *name == task.task.file) {
                        self.open_file = i;
                    }
                }
                if let Some(report) = self.reports.iter().find(|r| r.id == *id) {
                    verdict_label(ui, report);
                }
            });
        }
        ui.separator();
        let checking = self.checking.as_ref().map(|run| self.checker.progress(run));
        ui.horizontal(|ui| {
            // Never disabled: egui's focus stays on a clicked button that is disabled, and the
            // editor then takes none.
            let button = ui
                .button("Check (public views)")
                .on_hover_text("every task of this lab, judged as the grader judges it on the views you can see");
            if button.clicked() && checking.is_none() {
                self.start_check();
            }
            status.check_button = Some(status::rect(button.rect));
            if let Some((arrived, all)) = checking {
                ui.label(format!("checking: {arrived} of {all} tasks"));
            }
        });
        status.checking = checking.is_some();
        status.reports = self.reports.iter().map(|r| (r.id.clone(), r.verdict().as_str().to_owned())).collect();
        status.hints.clear();
        status.diagnosing = false;
        let Some(task) = tasks.iter().find(|t| Some(t.task.id.as_str()) == self.task.as_deref()) else { return };
        if let Some(report) = self.reports.iter().find(|r| r.id == task.task.id) {
            report_ui(ui, report);
            status.hints = report.hint_lines();
        }
        let diagnosing = self.diagnosing.as_ref().is_some_and(|d| d.task() == task.task.id);
        if diagnosing {
            ui.label("looking for a known mistake that gives these pictures…");
        }
        status.diagnosing = diagnosing;
        ui.separator();
        let text = &self.files[self.open_file].1;
        for (function, line) in editor::function_lines(text, &task.task.functions) {
            if ui.link(format!("fn {function}  (line {line})")).clicked() {
                self.scroll_to = Some(line);
            }
        }
        ui.separator();
        let mut markdown = bundle.text(&format!("tasks/{}", task.task.instructions)).unwrap_or_default();
        markdown.push_str("\n\n");
        markdown.push_str(&task.judging());
        egui_commonmark::CommonMarkViewer::new().show(ui, &mut self.markdown, &markdown);
    }

    fn editor_ui(&mut self, ui: &mut egui::Ui, status: &mut Status) {
        status.tabs.clear();
        ui.horizontal(|ui| {
            for (i, (name, _)) in self.files.iter().enumerate() {
                let tab = ui.selectable_label(self.open_file == i, name);
                if tab.clicked() {
                    self.open_file = i;
                }
                status.tabs.push((name.clone(), status::rect(tab.rect)));
            }
        });
        let path = Path::new("shaders").join(self.lab.name()).join(&self.files[self.open_file].0);
        let marks: Vec<Mark> = self
            .diagnostics
            .iter()
            .filter(|d| d.path == path)
            .map(|d| Mark { line: d.line as usize, message: d.message.clone() })
            .collect();
        egui::Panel::bottom("diagnostics").resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical().max_height(160.0).show(ui, |ui| {
                // The page's own notice, outside the canvas, offers the reload: a lost device
                // draws nothing more here.
                if let Some(why) = self.gpu.lost() {
                    ui.colored_label(
                        egui::Color32::from_rgb(230, 90, 80),
                        format!("The browser lost the graphics device ({why}). Your files are kept."),
                    );
                }
                if self.abandoned {
                    ui.colored_label(
                        egui::Color32::from_rgb(230, 90, 80),
                        "This code did not finish drawing when the page last ran it (a loop that never ends \
                         stalls the browser's GPU). It is kept here but not drawn: change it to draw it again.",
                    );
                } else if self.diagnostics.is_empty() && self.frame_error.is_none() {
                    ui.label("Compiled: no errors.");
                }
                for d in &self.diagnostics {
                    ui.colored_label(egui::Color32::from_rgb(230, 90, 80), d.to_string());
                }
                if let Some(e) = &self.frame_error {
                    ui.colored_label(egui::Color32::from_rgb(230, 90, 80), e);
                }
                if !self.diagnostics.is_empty() {
                    ui.label("The pictures show your last version that compiled.");
                }
            });
        });
        let (name, text) = &mut self.files[self.open_file];
        let edited = editor::show(ui, name, text, &marks, self.scroll_to.take());
        status.editor = Some(status::rect(edited.rect));
        status.open_file = Some((name.clone(), text.len()));
        if edited.changed {
            if !storage::save(&storage::key(self.lab.name(), name), text) {
                self.frame_error = Some("the browser would not keep your edit (its storage is full or off)".into());
            }
            self.edited_at = Some(Instant::now());
        }
    }

    fn pictures_ui(
        &mut self,
        ui: &mut egui::Ui,
        render_state: &egui_wgpu::RenderState,
        compare: CompareMode,
        status: &mut Status,
    ) {
        if self.animate {
            self.time = (self.time + self.last_tick.elapsed().as_secs_f64().min(0.1)) % TIME_RANGE;
            self.stale = true;
        }
        self.last_tick = Instant::now();
        // The last frame's painting was submitted before this frame's UI runs: once the GPU
        // has done all that was submitted so far, that frame's draw is on the canvas.
        if let Some(draw) = self.unwatched.take() {
            let (shown, ctx) = (Arc::clone(&self.on_canvas), ui.ctx().clone());
            render_state.queue.on_submitted_work_done(move || {
                shown.fetch_max(draw, Ordering::Relaxed);
                ctx.request_repaint();
            });
        }
        if self.stale {
            self.stale = false;
            let started = Instant::now();
            self.draw(render_state);
            self.draws += 1;
            self.drawn_compile = self.compiles;
            self.draw_ms = started.elapsed().as_secs_f64() * 1e3;
            self.unwatched = Some(self.draws);
            ui.ctx().request_repaint();
        }
        status.draws = self.draws;
        status.drawn_compile = self.drawn_compile;
        status.shown = self.on_canvas.load(Ordering::Relaxed);
        status.draw_ms = self.draw_ms;
        let size = egui::vec2(PICTURE[0] as f32, PICTURE[1] as f32);
        let [student, reference] = [0, 1].map(|side| self.shown[side].as_ref().map(|(_, id)| *id));
        // Each area shows a whole picture: where a click maps to a pixel.
        let mut areas: Vec<egui::Rect> = Vec::new();
        let mut clicked = None;
        egui::ScrollArea::vertical().show(ui, |ui| {
            // The inspector above the pictures, in a band of its own, so that its close button
            // stays in sight.
            if let Some(inspector) = &self.inspector {
                let band = egui::vec2(ui.available_width(), 260.0);
                let close = ui
                    .allocate_ui(band, |ui| widgets::inspection(ui, inspector.pixel, inspector.comparison.as_ref()))
                    .inner;
                status.inspector_close = Some(status::rect(close.rect));
                if close.clicked() {
                    self.inspector = None;
                }
                ui.separator();
            }
            // A picture shown: where it is (for the script and for clicks), and whether it
            // was clicked.
            let mut take = |label: Option<&str>, response: &egui::Response| {
                if let Some(label) = label {
                    status.pictures.push((label.to_owned(), status::rect(response.rect)));
                }
                areas.push(response.rect);
                if response.clicked() {
                    clicked = response.interact_pointer_pos();
                }
            };
            // Captions above the pictures, not on them: a script compares the pictures as shown.
            let mut labelled = |ui: &mut egui::Ui, texture: Option<egui::TextureId>, label: &str| match texture {
                Some(texture) => {
                    ui.label(label);
                    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
                    widgets::picture(ui, rect, texture);
                    take(Some(label), &response);
                }
                None => {
                    ui.label(format!("{label}: nothing drawn yet"));
                }
            };
            match (compare, student, reference) {
                (CompareMode::Student, ..) => labelled(ui, student, "yours"),
                (CompareMode::Reference, ..) => labelled(ui, reference, "reference"),
                // The panel is narrow: one picture above the other.
                (CompareMode::SideBySide, ..) => {
                    labelled(ui, student, "yours");
                    labelled(ui, reference, "reference");
                }
                (CompareMode::Wipe | CompareMode::Difference, None, _) | (_, _, None) => {
                    ui.label("This view needs both pictures, and one has not been drawn yet.");
                }
                (CompareMode::Wipe, Some(student), Some(reference)) => {
                    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
                    widgets::wipe(ui, rect, student, reference, self.wipe);
                    if response.dragged()
                        && let Some(split) =
                            response.interact_pointer_pos().and_then(|p| widgets::wipe_drag(rect, self.wipe, p))
                    {
                        self.wipe = split;
                    }
                    take(None, &response);
                    status.wipe = Some((status::rect(rect), self.wipe));
                    response.on_hover_text("drag the line; click to inspect a pixel");
                }
                (CompareMode::Difference, Some(_), Some(_)) => {
                    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
                    take(None, &response);
                    match &self.difference.shown {
                        Some((texture, mean, _)) => {
                            widgets::picture(ui, rect, texture.id());
                            widgets::flip_legend(ui, rect);
                            widgets::corner_label(ui, rect, &format!("FLIP difference, mean {mean:.4}"));
                        }
                        None => widgets::corner_label(ui, rect, "computing the difference..."),
                    }
                }
            }
            if let Some(inspector) = &self.inspector {
                for area in &areas {
                    widgets::pixel_marker(ui, *area, inspector.pixel, PICTURE);
                }
            }
        });
        if let Some(pos) = clicked
            && let Some(area) = areas.iter().find(|a| a.contains(pos))
        {
            let at = (pos - area.min) / area.size();
            let pixel = [0, 1].map(|i| ((at[i] * PICTURE[i] as f32) as u32).min(PICTURE[i] - 1));
            self.inspector = Some(Inspection { pixel, pending: None, comparison: None, of_draw: None });
        }
        self.update_inspection(ui.ctx());
        status.inspection = self.inspector.as_ref().map(|i| match &i.comparison {
            Some(Ok(comparison)) => comparison.summary(),
            Some(Err(e)) => e.clone(),
            None => String::new(),
        });
        if compare == CompareMode::Difference {
            self.update_difference(ui.ctx());
        }
        status.difference = self.difference.shown.as_ref().map(|(_, mean, draw)| (*mean, *draw));
    }

    /// Keeps the inspector's values those of the pictures shown: read again (without waiting)
    /// once the pictures were drawn anew, one reading under way at a time.
    fn update_inspection(&mut self, ctx: &egui::Context) {
        let request = self.request();
        let draws = self.draws;
        let Some(inspector) = &mut self.inspector else { return };
        if self.switches.view == View::DepthMap {
            inspector.comparison = Some(Err("the depth map is the light's picture, not a fragment of the scene: \
                                             inspect the final image or the shadow term"
                .into()));
            return;
        }
        if let Some((pending, draw)) = &inspector.pending {
            if !pending.iter().all(|p| p.is_ready(&self.gpu)) {
                ctx.request_repaint_after(Duration::from_millis(16));
                return;
            }
            let draw = *draw;
            let [student, reference] = inspector.pending.take().expect("checked above").0.map(PendingReading::take);
            inspector.comparison = Some(match (student, reference) {
                (Ok(student), Ok(reference)) => Ok(Comparison::new(&student, &reference)),
                (Err(e), _) | (_, Err(e)) => Err(e.to_string()),
            });
            inspector.of_draw = Some(draw);
        }
        if inspector.of_draw != Some(draws) {
            let pixel = inspector.pixel;
            let started = self.student.inspect_later(&request, pixel).and_then(|student| {
                let reference = self.reference.inspect_later(&request, pixel)?;
                Ok([student, reference])
            });
            match started {
                Ok(pending) => inspector.pending = Some((pending, draws)),
                Err(e) => {
                    let why = match e {
                        shadelab_render::RenderError::NoShaders => "your shaders have not compiled yet".to_owned(),
                        e => e.to_string(),
                    };
                    inspector.comparison = Some(Err(why));
                    inspector.of_draw = Some(draws);
                }
            }
            ctx.request_repaint_after(Duration::from_millis(16));
        }
    }

    /// Keeps the difference picture up to date: once both pictures have come back (the copy
    /// started when they were drawn anew), FLIP of the two as FLIP's heat map. One copy is
    /// under way at a time, so a moving picture is caught up with, not queued behind.
    fn update_difference(&mut self, ctx: &egui::Context) {
        let gpu = &self.gpu;
        let difference = &mut self.difference;
        if let Some((pending, _)) = &difference.pending {
            if !pending.iter().all(|p| p.is_ready(gpu)) {
                ctx.request_repaint_after(Duration::from_millis(16));
                return;
            }
            let (pending, draw) = difference.pending.take().expect("checked above");
            let [student, reference] = pending.map(PendingImage::take);
            match (student, reference) {
                (Ok(student), Ok(reference)) => {
                    let d = shadelab_grade::metric::flip_pictures(&reference.to_rgba8(), &student.to_rgba8());
                    let [w, h] = [d.heat_map.width() as usize, d.heat_map.height() as usize];
                    let image = egui::ColorImage::from_rgb([w, h], d.heat_map.as_raw());
                    let texture = ctx.load_texture("difference", image, egui::TextureOptions::LINEAR);
                    difference.shown = Some((texture, d.mean(), draw));
                }
                (Err(e), _) | (_, Err(e)) => self.frame_error = Some(e.to_string()),
            }
        }
        if difference.shown.as_ref().is_none_or(|(.., draw)| *draw != self.draws)
            && let [Some((student, _)), Some((reference, _))] = &self.shown
        {
            difference.pending = Some(([student, reference].map(|t| PendingImage::new(gpu, t)), self.draws));
            ctx.request_repaint_after(Duration::from_millis(16));
        }
    }

    /// Draws both pictures where egui samples them. The targets hold display values, which is
    /// what egui takes a texture's texels to be, so nothing is copied or converted; a target
    /// made anew (a new size) is registered anew.
    /// What the pictures show now.
    fn request(&self) -> RenderRequest {
        let mut request = RenderRequest::new(&self.scene, PICTURE[0], PICTURE[1], self.time);
        self.switches.apply(self.lab, &mut request);
        request
    }

    fn draw(&mut self, render_state: &egui_wgpu::RenderState) {
        let request = self.request();
        self.frame_error = None;
        // The first frame of newly compiled code is noted until the GPU has done it (see
        // `storage::DRAWING`).
        let watched = std::mem::take(&mut self.first_frame);
        if watched {
            storage::save(storage::DRAWING, &self.files_key());
        }
        for (side, renderer) in [&mut self.student, &mut self.reference].into_iter().enumerate() {
            if side == 0 && self.abandoned {
                continue;
            }
            let picture = match renderer.draw(&request) {
                Ok(picture) => picture,
                Err(e) => {
                    self.frame_error = Some(e.to_string());
                    continue;
                }
            };
            if self.shown[side].as_ref().is_some_and(|(shown, _)| shown == picture) {
                continue;
            }
            let view = picture.create_view(&Default::default());
            let mut egui_renderer = render_state.renderer.write();
            let id = match self.shown[side].take() {
                Some((_, id)) => {
                    egui_renderer.update_egui_texture_from_wgpu_texture(
                        &render_state.device,
                        &view,
                        wgpu::FilterMode::Linear,
                        id,
                    );
                    id
                }
                None => egui_renderer.register_native_texture(&render_state.device, &view, wgpu::FilterMode::Linear),
            };
            self.shown[side] = Some((picture.clone(), id));
        }
        if watched {
            // A lost device may also answer that its work is done: the note stays then.
            let gpu = self.gpu.clone();
            render_state.queue.on_submitted_work_done(move || {
                if gpu.lost().is_none() {
                    storage::remove(storage::DRAWING);
                }
            });
        }
    }
}

/// The page around the canvas.
mod page {
    use eframe::egui_wgpu::wgpu;

    /// Shows the page's notice of a lost device (`#device-lost` in index.html, with its Reload
    /// button) once `device` is lost: the canvas is drawn on that device, so nothing drawn in
    /// it could say so.
    pub fn on_device_lost(device: &wgpu::Device) {
        #[cfg(target_arch = "wasm32")]
        device.set_device_lost_callback(|reason, message| {
            let notice = web_sys::window().and_then(|w| w.document()).and_then(|d| d.get_element_by_id("device-lost"));
            if let Some(notice) = notice {
                if let Some(why) = notice.query_selector(".why").ok().flatten() {
                    why.set_text_content(Some(&format!("({reason:?}: {message})")));
                }
                let _ = notice.remove_attribute("hidden");
            }
        });
        #[cfg(not(target_arch = "wasm32"))]
        let _ = device;
    }
}

/// A task's verdict as a coloured word.
fn verdict_label(ui: &mut egui::Ui, report: &TaskReport) {
    let verdict = report.verdict();
    let colour = match verdict {
        shadelab_grade::report::Verdict::Pass => egui::Color32::from_rgb(40, 160, 60),
        _ => egui::Color32::from_rgb(220, 70, 60),
    };
    ui.label(egui::RichText::new(verdict.as_str().to_uppercase()).color(colour).strong());
}

/// A checked task: its verdict and score, why it could not be judged, and each failing view
/// with where it differs.
fn report_ui(ui: &mut egui::Ui, report: &TaskReport) {
    ui.horizontal(|ui| {
        verdict_label(ui, report);
        let (passed, views) = report.views_passing(None);
        ui.label(format!("{passed} of {views} views pass"));
    });
    for e in report.error.iter().chain(&report.diagnostics) {
        ui.label(egui::RichText::new(e).monospace());
    }
    for v in report.views.iter().filter(|v| !v.isolated.passed) {
        ui.label(format!("{} ({}): {}", v.view, v.output, v.feedback.as_deref().unwrap_or("differs")));
    }
    for line in report.hint_lines() {
        ui.label(egui::RichText::new(line).strong());
    }
}

/// The pixel inspector: the pinned pixel, both sides' readings on their way (and the draw they
/// are of), and the last comparison (and its draw).
struct Inspection {
    pixel: [u32; 2],
    pending: Option<([PendingReading; 2], u64)>,
    comparison: Option<Result<Comparison, String>>,
    of_draw: Option<u64>,
}

/// The FLIP difference of the two pictures, which needs them back on the CPU.
#[derive(Default)]
struct Difference {
    /// Both pictures on their way back, and the draw they are of (`LabSession::draws`).
    pending: Option<([PendingImage; 2], u64)>,
    /// The heat map, its mean FLIP error and the draw it is of.
    shown: Option<(egui::TextureHandle, f32, u64)>,
}

fn join(diagnostics: &[Diagnostic]) -> String {
    diagnostics.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")
}
