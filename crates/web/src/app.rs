//! The page's driver of the workbench's [`Session`]: the session's effects carried out in the
//! browser's event loop, on eframe's device, and the shared UI (`shadelab-widgets`) drawn
//! around the page's own editor.
//!
//! What the native workbench does on threads happens here without waiting: an edit is
//! compiled once the text has rested (see [`Files`]), pictures are drawn where egui samples
//! them, and readbacks and checks are asked each frame whether they have arrived.

use crate::bench::Bench;
use crate::fetch;
use crate::page;
use crate::status::{self, Status};
use crate::storage;
use crate::transfer;
use crate::url;
use eframe::egui_wgpu::{self, wgpu};
use shadelab_effects::{Executor, PendingDifference};
use shadelab_grade::archive;
use shadelab_grade::bundle::Bundle;
use shadelab_render::assets::MemoryAssets;
use shadelab_render::shader::Diagnostic;
use shadelab_render::{ColourTarget, CompareMode, Gpu, Lab, Scene};
use shadelab_widgets as widgets;
use shadelab_workbench::{Effect, Event, Files, Frame, Session};
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use web_time::{Duration, Instant};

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
    Ready(Box<Page>),
}

/// The session and what the page carries its effects out with.
struct Page {
    session: Session,
    bundle: Bundle,
    labs: Vec<Lab>,
    /// Per scene file (the manifest's path) the student's renderer and the reference's, the
    /// checkers, and the readings and checks under way.
    executor: Executor<String, MemoryAssets>,
    lab: LabDriver,
    /// Files picked for upload, as they arrive.
    picked: transfer::Picked,
    /// What the last download or upload did.
    notice: Option<String>,
    /// The frame benchmark, when the page was opened with `?bench`.
    bench: Option<Bench>,
    /// The shared window's state.
    window: widgets::Window,
}

/// The open lab: the student's files in the editor, and its pictures on screen.
struct LabDriver {
    /// The page's device (eframe's), which the renderers and the checker draw on.
    gpu: Gpu,
    /// The lab's files as the student has them.
    files: Files,
    /// The pictures egui shows: each renderer's own colour target, with its id in egui.
    shown: [Option<(wgpu::Texture, egui::TextureId)>; 2],
    /// The difference of the pictures: being read back, and the last one computed.
    difference: Difference,
    /// A draw's failure that is not the student's text (the device's, the storage's).
    frame_error: Option<String>,
    /// The student's code last compiled has not been drawn yet: its first frame is watched
    /// (see [`storage::DRAWING`]).
    first_frame: bool,
    /// The kept code's first frame never finished when the page last ran it, so it is not
    /// drawn until the student changes it.
    abandoned: bool,
    /// The lab opened on such code: the session's first compile of it is not carried out.
    skip_compile: bool,
    compiles: u64,
    draws: u64,
    /// The compile the pictures last drawn show.
    drawn_compile: u64,
    /// The last draw whose frame the GPU has finished, the page's painting of it included.
    on_canvas: Arc<AtomicU64>,
    /// A draw whose frame (painted after this frame's UI) is not watched yet.
    unwatched: Option<u64>,
    draw_ms: f64,
    compile_ms: f64,
    last_tick: Instant,
    /// The live verdicts were asked for, and start once the latest draw is on the canvas: their
    /// renders share the GPU's queue with the pictures, and a student waits for the pictures
    /// first (their arrival is known only once all work submitted before it is done).
    live_waiting: bool,
}

impl WebWorkbench {
    /// The app on eframe's device, fetching the bundle from `base` (relative to the page;
    /// natively, where there is no page, the bundle folder at that path).
    pub fn fetching(cc: &eframe::CreationContext<'_>, base: &'static str) -> Self {
        let arrival: Arrival = Rc::default();
        let fetching = {
            let (sink, ctx) = (Rc::clone(&arrival), cc.egui_ctx.clone());
            async move {
                *sink.borrow_mut() = Some(fetch::bundle(base).await);
                ctx.request_repaint();
            }
        };
        #[cfg(target_arch = "wasm32")]
        wasm_bindgen_futures::spawn_local(fetching);
        #[cfg(not(target_arch = "wasm32"))]
        pollster::block_on(fetching);
        Self { render_state: cc.wgpu_render_state.clone(), state: State::Loading(arrival), status: Status::default() }
    }

    fn start(&mut self) {
        let State::Loading(arrival) = &self.state else { return };
        let Some(arrived) = arrival.borrow_mut().take() else { return };
        let Some(render_state) = &self.render_state else {
            self.state = State::Failed("this browser gave the page no WebGPU device".into());
            return;
        };
        self.state = match arrived.and_then(|bundle| Page::new(bundle, render_state)) {
            Ok(page) => {
                page::on_device_lost(&render_state.device);
                log::info!("the {} lab is ready", page.lab.files.lab());
                State::Ready(Box::new(page))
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
            State::Ready(page) => {
                status.state = "ready";
                let render_state = self.render_state.as_ref().expect("a page has a device");
                status.backend = Some(render_state.adapter.get_info().backend.to_str().to_owned());
                page.ui(ui, render_state, status);
            }
        }
        status.publish();
    }
}

impl Page {
    fn new(bundle: Bundle, render_state: &egui_wgpu::RenderState) -> Result<Self, String> {
        let labs = bundle.labs();
        let query = url::query();
        let asked = url::param(&query, "lab").and_then(|name| labs.iter().copied().find(|l| l.name() == name));
        let first = asked.or(labs.first().copied()).ok_or("the bundle has no lab with a handout")?;
        let tasks = bundle.tasks().map_err(|e| e.to_string())?;
        let first_task = tasks.iter().find(|t| t.lab() == first).map(|t| t.task.id.clone());
        let mut session =
            Session::new(tasks, first_task.as_deref(), CompareMode::SideBySide).map_err(|e| e.to_string())?;
        if let Some(kept) = storage::load(storage::VIEWS) {
            session.handle(Event::ViewsKept(shadelab_workbench::views_from_json(&kept)));
        }
        let gpu =
            Gpu::from_parts(render_state.adapter.clone(), render_state.device.clone(), render_state.queue.clone());
        let pack = bundle.reference().map_err(|e| e.to_string())?;
        // Only shown: 8-bit targets, half the bytes a sample of float ones, which SwiftShader
        // pays for in every sample.
        let tasks = session.tasks().to_vec();
        let executor = Executor::new(&gpu, bundle.assets(), tasks, pack, &labs, ColourTarget::Display)?;
        let lab = LabDriver::new(&bundle, gpu, session.lab())?;
        let mut page = Self {
            session,
            bundle,
            labs,
            executor,
            lab,
            picked: transfer::Picked::default(),
            notice: None,
            bench: url::param(&query, "bench").map(|_| Bench::default()),
            window: Default::default(),
        };
        page.carry_out(render_state);
        Ok(page)
    }

    /// The whole page; what it shows goes into `status` too.
    fn ui(&mut self, ui: &mut egui::Ui, render_state: &egui_wgpu::RenderState, status: &mut Status) {
        let ctx = ui.ctx().clone();
        let passed = std::mem::replace(&mut self.lab.last_tick, Instant::now()).elapsed();
        let mut events = self.lab.poll(&ctx, render_state, &mut self.executor, passed);
        events.push(Event::Tick(passed.as_secs_f64()));
        let picked: Vec<_> = self.picked.borrow_mut().drain(..).collect();
        for (name, bytes) in picked {
            self.notice = Some(match archive::unpack(&name, &bytes) {
                Ok(unpacked) => {
                    events.push(Event::FilesChanged);
                    self.take_upload(&name, unpacked)
                }
                Err(e) => e,
            });
        }

        if let Some(bench) = &mut self.bench {
            // The page's own work first (its first pictures, the live verdicts), which would
            // share the GPU with the frames timed.
            let idle = !self.executor.under_way()
                && !self.lab.live_waiting
                && self.lab.on_canvas.load(Ordering::Relaxed) >= self.lab.draws;
            let scene = self.session.scene().clone();
            let pairs = self.executor.pairs();
            if idle {
                // The bench wakes the page only for its own steps: a failure here ends it.
                match pairs.get(self.session.task().task.scene.clone(), || Ok(scene.clone())) {
                    Ok([_, reference]) => bench.step(reference, &scene, self.session.time(), &self.lab.gpu, &ctx),
                    Err(e) => bench.error = Some(e),
                }
            }
            status.bench = Some((bench.results.clone(), bench.error.clone(), bench.done()));
            if !idle {
                ctx.request_repaint_after(Duration::from_millis(50));
            }
        }
        let mut shell = PageShell {
            lab: &mut self.lab,
            executor: &self.executor,
            status,
            bundle: &self.bundle,
            labs: &self.labs,
            notice: &mut self.notice,
            picked: &self.picked,
        };
        let layout = self.window.show(ui, &self.session, &mut shell, &mut events);
        let rects = |places: Vec<(String, egui::Rect)>| places.into_iter().map(|(k, r)| (k, status::rect(r))).collect();
        status.labs = rects(layout.labs);
        status.tasks = rects(layout.tasks);
        status.check_button = layout.check.map(status::rect);
        status.parameter_controls = rects(layout.parameters);
        status.view_links = rects(layout.views);
        status.compare = rects(layout.toolbar.compare);
        status.views = rects(layout.toolbar.views);
        status.pictures = rects(layout.pictures.pictures.into_iter().map(|(c, r)| (c.to_owned(), r)).collect());
        status.wipe = layout.pictures.wipe.map(|(r, split)| (status::rect(r), split));
        status.inspector_close = layout.inspector_close.map(status::rect);

        if self.session.handle_all(events) {
            ctx.request_repaint();
        }
        self.carry_out(render_state);
        // Opening a task opens its file in the editor.
        self.lab.files.follow(&self.session.task().task);
        if self.session.compare() == CompareMode::Difference
            && let Some(event) = self.lab.update_difference(&ctx, self.session.frame())
        {
            self.session.handle(event);
        }
        if self.session.busy() {
            ctx.request_repaint();
        }
        self.lab.settle(&ctx);
        self.publish(status);
    }

    /// Carries out what the session asks for, and what its answers ask for in turn (a
    /// compile asks for a frame, a frame for the live verdicts).
    fn carry_out(&mut self, render_state: &egui_wgpu::RenderState) {
        loop {
            let effects = self.session.effects();
            if effects.is_empty() {
                return;
            }
            for effect in effects {
                // The session's scene is its frames' (the open task's, or the view's it jumped to).
                match effect {
                    Effect::Compile { lab, scene } => {
                        if lab != self.lab.files.lab() {
                            match LabDriver::new(&self.bundle, self.lab.gpu.clone(), lab) {
                                Ok(driver) => self.lab = driver,
                                Err(e) => {
                                    self.lab.frame_error = Some(e);
                                    continue;
                                }
                            }
                        }
                        // A failure of text the student is still typing is held (see `Files::answer`).
                        let compiled = self.lab.compile(&mut self.executor, &scene, self.session.scene());
                        if let Some(result) = compiled.and_then(|result| self.lab.files.answer(result)) {
                            self.session.handle(Event::Compiled(result));
                        }
                    }
                    Effect::Render(frame) => {
                        let event = self.lab.draw(&mut self.executor, render_state, self.session.scene(), &frame);
                        self.session.handle(event);
                    }
                    Effect::Inspect { pixel, frame } => {
                        let scene = self.session.scene();
                        self.executor.inspect(frame.scene, || Ok(scene.clone()), &frame.request, pixel);
                    }
                    Effect::Check { id, task } => self.executor.check(id, &task, |_| self.lab.files.student()),
                    Effect::CheckLab { .. } => self.lab.live_waiting = true,
                    Effect::KeepViews(json) => {
                        if !storage::save(storage::VIEWS, &json) {
                            let why = "the browser would not keep your saved views (its storage is full or off)";
                            self.session.handle(Event::ViewsNotKept(why.into()));
                        }
                    }
                    Effect::Measure(frame) => {
                        let scene = self.session.scene();
                        self.executor.measure_later(frame.id, frame.scene, || Ok(scene.clone()), &frame.request);
                    }
                }
            }
        }
    }

    /// What the page shows, for scripts: the session's state and where its controls are.
    fn publish(&self, status: &mut Status) {
        let lab = &self.lab;
        status.session = self.session.summary();
        status.compiles = lab.compiles;
        status.draws = lab.draws;
        status.drawn_compile = lab.drawn_compile;
        status.shown = lab.on_canvas.load(Ordering::Relaxed);
        status.draw_ms = lab.draw_ms;
        status.compile_ms = lab.compile_ms;
        status.frame_error = lab.frame_error.clone();
        status.abandoned = lab.abandoned;
        status.files_key = Some(lab.files.key());
        status.device_lost = lab.gpu.lost();
        status.notice = self.notice.clone();
        status.difference = match &lab.difference.shown {
            Some(widgets::HeatMap { heat: widgets::Heat::Flip(mean), frame: draw, .. }) => Some((*mean, *draw)),
            _ => None,
        };
    }

    /// Takes uploaded files as the student's: kept in the browser, and the open lab's put in
    /// the editor (the caller hands the session the change).
    fn take_upload(&mut self, name: &str, unpacked: archive::Unpacked) -> String {
        let mut refused = false;
        for (lab, file, text) in &unpacked.files {
            refused |= !storage::save(&storage::key(lab.name(), file), text);
            if *lab == self.lab.files.lab() {
                self.lab.files.replace(file, text);
            }
        }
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

impl LabDriver {
    fn new(bundle: &Bundle, gpu: Gpu, lab: Lab) -> Result<Self, String> {
        let files = lab
            .files()
            .iter()
            .map(|name| {
                let kept = storage::load(&storage::key(lab.name(), name));
                let text = kept.map_or_else(|| bundle.handout(lab, name).map_err(|e| e.to_string()), Ok)?;
                Ok(((*name).to_owned(), text))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let mut driver = Self {
            gpu,
            files: Files::new(lab, files),
            shown: [None, None],
            difference: Difference::default(),
            frame_error: None,
            first_frame: false,
            abandoned: false,
            skip_compile: false,
            compiles: 0,
            draws: 0,
            drawn_compile: 0,
            on_canvas: Arc::default(),
            unwatched: None,
            draw_ms: 0.0,
            compile_ms: 0.0,
            last_tick: Instant::now(),
            live_waiting: false,
        };
        driver.abandoned = storage::load(storage::DRAWING).is_some_and(|noted| noted == driver.files.key());
        driver.skip_compile = driver.abandoned;
        Ok(driver)
    }

    /// Compiles the student's files into every scene's renderer, the scene at `file` first
    /// (made when missing): the result, or `None` when the code kept from a stalled first
    /// frame is not to be compiled until the student changes it. On failure the last good
    /// shaders keep drawing.
    fn compile(
        &mut self,
        executor: &mut Executor<String, MemoryAssets>,
        file: &str,
        scene: &Scene,
    ) -> Option<Result<Duration, Vec<Diagnostic>>> {
        if std::mem::take(&mut self.skip_compile) {
            return None;
        }
        let started = Instant::now();
        let result = self.files.shader_set().and_then(|set| {
            executor.compile(set, file.to_owned(), || Ok(scene.clone())).unwrap_or_else(|e| {
                self.frame_error = Some(e);
                Ok(())
            })
        });
        self.first_frame |= result.is_ok();
        self.abandoned = false;
        self.compiles += 1;
        self.compile_ms = started.elapsed().as_secs_f64() * 1e3;
        // Live verdicts of code the student has since changed would mislead.
        self.live_waiting = false;
        Some(result.map(|()| started.elapsed()))
    }

    /// Draws both pictures of `frame` where egui samples them. The targets hold display
    /// values, which is what egui takes a texture's texels to be, so nothing is copied or
    /// converted; a target made anew (another scene, a new size) is registered anew.
    fn draw(
        &mut self,
        executor: &mut Executor<String, MemoryAssets>,
        render_state: &egui_wgpu::RenderState,
        scene: &Scene,
        frame: &Frame,
    ) -> Event {
        let started = Instant::now();
        self.frame_error = None;
        // The first frame of newly compiled code is noted until the GPU has done it (see
        // `storage::DRAWING`).
        let watched = std::mem::take(&mut self.first_frame);
        if watched {
            storage::save(storage::DRAWING, &self.files.key());
        }
        let abandoned = self.abandoned;
        let mut failure = None;
        let mut pictures: [Option<wgpu::Texture>; 2] = [None, None];
        match executor.pairs().get(frame.scene.clone(), || Ok(scene.clone())) {
            Ok(renderers) => {
                for (side, renderer) in renderers.iter_mut().enumerate() {
                    if side == 0 && abandoned {
                        continue;
                    }
                    match renderer.draw(&frame.request) {
                        Ok(picture) => pictures[side] = Some(picture.clone()),
                        Err(e) => failure = Some(e.to_string()),
                    }
                }
            }
            Err(e) => failure = Some(e),
        }
        for (side, picture) in pictures.into_iter().enumerate() {
            let Some(picture) = picture else { continue };
            if self.shown[side].as_ref().is_some_and(|(shown, _)| *shown == picture) {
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
            self.shown[side] = Some((picture, id));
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
        self.draws += 1;
        self.drawn_compile = self.compiles;
        self.draw_ms = started.elapsed().as_secs_f64() * 1e3;
        self.unwatched = Some(self.draws);
        match failure {
            Some(e) => {
                self.frame_error = Some(e.clone());
                Event::DrawFailed(e)
            }
            None => Event::Drawn { frame: frame.id, student: !abandoned, reference: true, whole: true },
        }
    }

    /// The news of the work under way: the inspector's readings, the checks' verdicts, and a
    /// rested edit. Until they arrive the page keeps drawing frames, so that the browser's
    /// callbacks run.
    fn poll(
        &mut self,
        ctx: &egui::Context,
        render_state: &egui_wgpu::RenderState,
        executor: &mut Executor<String, MemoryAssets>,
        passed: Duration,
    ) -> Vec<Event> {
        let soon = Duration::from_millis(16);
        // The last frame's painting was submitted before this frame's UI runs: once the GPU
        // has done all that was submitted so far, that frame's draw is on the canvas.
        if let Some(draw) = self.unwatched.take() {
            let (shown, ctx) = (Arc::clone(&self.on_canvas), ctx.clone());
            render_state.queue.on_submitted_work_done(move || {
                shown.fetch_max(draw, Ordering::Relaxed);
                ctx.request_repaint();
            });
        }
        // Until then the page keeps drawing frames: on WebGL2 the GPU's word that work is done
        // comes only with a later submission.
        if self.on_canvas.load(Ordering::Relaxed) < self.draws {
            ctx.request_repaint_after(soon);
        }
        // Waiting live verdicts start once the latest draw is on the canvas (the frames
        // until then are asked for above) and the student has paused: renders of code they
        // are typing would hold up the pictures of their next edit.
        if self.live_waiting && self.on_canvas.load(Ordering::Relaxed) >= self.draws && self.files.settled() {
            self.live_waiting = false;
            if let Err(e) = self.files.student().and_then(|student| executor.check_lab(&student)) {
                self.frame_error = Some(e);
            }
        }
        let mut events = executor.poll();
        if executor.under_way() {
            ctx.request_repaint_after(soon);
        }
        if self.files.rest(passed) {
            events.push(Event::FilesChanged);
        }
        if let Some(diagnostics) = self.files.settled_failure() {
            events.push(Event::Compiled(Err(diagnostics)));
        }
        events
    }

    /// Wakes the page when an edit will have rested.
    fn settle(&self, ctx: &egui::Context) {
        if let Some(rest) = self.files.rests_in() {
            ctx.request_repaint_after(rest);
        }
    }

    /// Keeps the difference picture up to date: once both pictures have come back (the copy
    /// started when they were drawn anew), FLIP of the two as FLIP's heat map. One copy is
    /// under way at a time, so a moving picture is caught up with, not queued behind. The
    /// session's news of a difference of the pictures on screen, its `frame`'s.
    fn update_difference(&mut self, ctx: &egui::Context, frame: u64) -> Option<Event> {
        let gpu = &self.gpu;
        let difference = &mut self.difference;
        let mut news = None;
        if let Some(pending) = &difference.pending {
            if !pending.is_ready(gpu) {
                ctx.request_repaint_after(Duration::from_millis(16));
                return None;
            }
            match difference.pending.take().expect("checked above").take() {
                Ok(d) => {
                    widgets::HeatMap::show(&mut difference.shown, ctx, &d.heat_map, d.heat, d.frame);
                    news = d.event(frame).filter(|_| d.frame == self.draws);
                }
                Err(e) => self.frame_error = Some(e),
            }
        }
        if difference.shown.as_ref().is_none_or(|shown| shown.frame != self.draws)
            && let [Some((student, _)), Some((reference, _))] = &self.shown
        {
            difference.pending = Some(PendingDifference::new(gpu, student, reference, self.draws));
            ctx.request_repaint_after(Duration::from_millis(16));
        }
        news
    }
}

/// What the page adds to the shared window, from the page's state beside the session.
struct PageShell<'a> {
    lab: &'a mut LabDriver,
    executor: &'a Executor<String, MemoryAssets>,
    status: &'a mut Status,
    bundle: &'a Bundle,
    labs: &'a [Lab],
    notice: &'a mut Option<String>,
    picked: &'a transfer::Picked,
}

impl widgets::Shell for PageShell<'_> {
    fn textures(&self) -> widgets::Textures {
        let [student, reference] = [0, 1].map(|side| self.lab.shown[side].as_ref().map(|(_, id)| *id));
        let difference = self.lab.difference.shown.as_ref().map(widgets::HeatMap::texture);
        widgets::Textures { student, reference, difference }
    }

    fn instructions(&self, path: &str) -> Result<String, String> {
        self.bundle.text(&format!("tasks/{path}")).map_err(|e| e.to_string())
    }

    fn has_editor(&self) -> bool {
        true
    }

    /// Download and Upload of the student's files.
    fn above_tasks(&mut self, ui: &mut egui::Ui, _session: &Session, _events: &mut Vec<Event>) {
        let status = &mut *self.status;
        ui.horizontal_wrapped(|ui| {
            let download =
                ui.button("Download").on_hover_text("your files of every lab, as a zip laid out like shaders/");
            status.download_button = Some(status::rect(download.rect));
            if download.clicked() {
                let name = "shadelab-submission.zip";
                let files = submission_files(self.labs, self.lab, self.bundle);
                *self.notice = Some(match transfer::download(name, &archive::pack(&files), "application/zip") {
                    Ok(()) => format!("downloaded {name}"),
                    Err(e) => e,
                });
            }
            let upload = ui.button("Upload").on_hover_text("WGSL files or a submission zip: they replace your files");
            status.upload_button = Some(status::rect(upload.rect));
            if upload.clicked() {
                transfer::pick(self.picked.clone(), ui.ctx().clone());
            }
            if let Some(notice) = &*self.notice {
                ui.label(notice);
            }
        });
        ui.separator();
    }

    /// How far the live verdicts and the hint are, on one line that is always there: a line
    /// that came and went with them would move the parameters' header under the pointer
    /// (they start when an edit has rested, often as the student reaches for it). Then the
    /// open file's task functions as links.
    fn below_check(&mut self, ui: &mut egui::Ui, session: &Session) {
        let lab = &mut *self.lab;
        let line = match (self.executor.live_progress(), self.executor.diagnosing()) {
            (Some((arrived, all)), _) => format!("live verdicts: {arrived} of {all} tasks judged"),
            (None, true) => "looking for a known mistake that gives these pictures…".to_owned(),
            (None, false) => "live verdicts: every task, once your edit has settled".to_owned(),
        };
        ui.add(egui::Label::new(line).truncate());
        widgets::function_links(ui, session, &mut lab.files);
    }

    /// The page's own notices, outside the canvas: a lost device draws nothing more here,
    /// and code that stalled the browser is not drawn (its diagnostics would be stale).
    fn notices(&mut self, ui: &mut egui::Ui) -> bool {
        let red = egui::Color32::from_rgb(230, 90, 80);
        if let Some(why) = self.lab.gpu.lost() {
            ui.colored_label(red, format!("The browser lost the graphics device ({why}). Your files are kept."));
        }
        if let Some(e) = &self.lab.frame_error {
            ui.colored_label(red, e);
        }
        if self.lab.abandoned {
            ui.colored_label(
                red,
                "This code did not finish drawing when the page last ran it (a loop that never ends \
                 stalls the browser's GPU). It is kept here but not drawn: change it to draw it again.",
            );
        }
        !self.lab.abandoned
    }

    /// A download.
    fn save_screenshot(&mut self, name: &str, png: &[u8]) -> Result<String, String> {
        transfer::download(name, png, "image/png").map(|()| format!("as the download {name}"))
    }

    /// The lab's files as tabs, and the open one in the editor, its diagnostics marked.
    fn editor(&mut self, ui: &mut egui::Ui, session: &Session) {
        let (lab, status) = (&mut *self.lab, &mut *self.status);
        let edited = widgets::files_editor(ui, session, &mut lab.files);
        status.tabs = edited.tabs.into_iter().map(|(name, rect)| (name, status::rect(rect))).collect();
        status.editor = Some(status::rect(edited.rect));
        let folder = lab.files.lab().name();
        let (name, text) = lab.files.open_file();
        status.open_file = Some((name.to_owned(), text.len()));
        if edited.changed && !storage::save(&storage::key(folder, name), text) {
            lab.frame_error = Some("the browser would not keep your edit (its storage is full or off)".into());
        }
    }
}

/// Every lab's files as the student has them: the open lab's from `editor`, the others'
/// as the browser keeps them, or the handout's.
fn submission_files(labs: &[Lab], editor: &LabDriver, bundle: &Bundle) -> Vec<(Lab, String, String)> {
    let mut files = Vec::new();
    for &lab in labs {
        for name in lab.files() {
            let open = (lab == editor.files.lab()).then(|| editor.files.text(name)).flatten();
            let text = match open {
                Some(text) => Some(text.to_owned()),
                None => storage::load(&storage::key(lab.name(), name)).or_else(|| bundle.handout(lab, name).ok()),
            };
            if let Some(text) = text {
                files.push((lab, (*name).to_owned(), text));
            }
        }
    }
    files
}

/// The FLIP difference of the two pictures, which needs them back on the CPU.
#[derive(Default)]
struct Difference {
    /// Both pictures on their way back, of a draw (`LabDriver::draws`).
    pending: Option<PendingDifference>,
    /// The heat map, what it measures and the draw it is of (`frame`).
    shown: Option<widgets::HeatMap>,
}
