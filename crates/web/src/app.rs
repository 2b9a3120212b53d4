//! The page's app: the workbench's [`Session`] with its effects carried out by
//! [`Polled`] in the browser's event loop, on eframe's device, and the shared UI
//! (`shadelab-widgets`) drawn around the page's own editor, Download and Upload. The pictures
//! are the renderers' own targets, copied to the canvas by the page's own pipeline (`shown`).

use crate::fetch;
use crate::page;
use crate::shown::Shown;
use crate::status::{self, Status};
use crate::still::Still;
use crate::storage::Storage;
use crate::transfer;
use crate::url;
use eframe::egui_wgpu;
use shadelab_effects::polled::{self, Polled, Store};
use shadelab_frame_bench::Bench;
use shadelab_grade::archive;
use shadelab_grade::bundle::Bundle;
use shadelab_render::{CompareMode, Gpu};
use shadelab_widgets as widgets;
use shadelab_workbench::{Event, Session};
use std::cell::RefCell;
use std::rc::Rc;
use web_time::Duration;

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

/// The session, its driver, and what the page shows beside them.
struct Page {
    session: Session,
    polled: Polled<Storage>,
    /// The driver's pictures as egui knows them.
    shown: Shown,
    /// The difference view's heat map.
    heat_map: Option<widgets::HeatMap>,
    /// Files picked for upload, as they arrive.
    picked: transfer::Picked,
    /// What the last download or upload did.
    notice: Option<String>,
    /// The frame benchmark, when the page was opened with `?bench`.
    bench: Option<Bench>,
    /// The shared window's state.
    window: widgets::Window,
    /// The window's panels of the frame before, and their copies.
    still: Still,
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
        // The panels' colour is the canvas's clear (see `clear_color`), not a mesh over it.
        cc.egui_ctx.all_styles_mut(|style| style.visuals.panel_fill = egui::Color32::TRANSPARENT);
        Self { render_state: cc.wgpu_render_state.clone(), state: State::Loading(arrival), status: Status::default() }
    }

    fn start(&mut self, ctx: &egui::Context) {
        let State::Loading(arrival) = &self.state else { return };
        let Some(arrived) = arrival.borrow_mut().take() else { return };
        let Some(render_state) = &self.render_state else {
            self.state = State::Failed("this browser gave the page no WebGPU device".into());
            return;
        };
        self.state = match arrived.and_then(|bundle| Page::new(bundle, render_state, ctx)) {
            Ok(page) => {
                page::on_device_lost(&render_state.device);
                // On a CPU renderer (SwiftShader, where a browser has no GPU for the page) each
                // frame of the window costs about 0.1 s of the GPU process, and a blinking
                // cursor asks for two a second while the student reads their code: a key then
                // often waits behind one. The cursor stands still there instead.
                if render_state.adapter.get_info().device_type == eframe::wgpu::DeviceType::Cpu {
                    ctx.all_styles_mut(|style| style.visuals.text_cursor.blink = false);
                }
                log::info!("the {} lab is ready", page.session.lab());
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
    /// The panels' colour: the window's background is cleared to it once a frame, and the
    /// panels paint none over it (their fill is transparent in the page's style). The panels
    /// cover the whole window, and SwiftShader shades and blends each fragment of their fill
    /// at every frame, where a clear costs it almost nothing.
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        clear_color(visuals)
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.start(ui.ctx());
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

/// The panels' colour, which the canvas is cleared to (see `WebWorkbench::clear_color`).
pub(crate) fn clear_color(visuals: &egui::Visuals) -> [f32; 4] {
    let theme = if visuals.dark_mode { egui::Visuals::dark() } else { egui::Visuals::light() };
    theme.panel_fill.to_normalized_gamma_f32()
}

impl Page {
    fn new(bundle: Bundle, render_state: &egui_wgpu::RenderState, ctx: &egui::Context) -> Result<Self, String> {
        let labs = bundle.labs();
        let query = url::query();
        let asked = url::param(&query, "lab").and_then(|name| labs.iter().copied().find(|l| l.name() == name));
        let first = asked.or(labs.first().copied()).ok_or("the bundle has no lab with a handout")?;
        let tasks = bundle.tasks().map_err(|e| e.to_string())?;
        let first_task = tasks.iter().find(|t| t.lab() == first).map(|t| t.task.id.clone());
        let mut session =
            Session::new(tasks, first_task.as_deref(), CompareMode::SideBySide).map_err(|e| e.to_string())?;
        if let Some(kept) = Storage.load(polled::VIEWS) {
            session.handle(Event::ViewsKept(shadelab_workbench::views_from_json(&kept)));
        }
        let gpu =
            Gpu::from_parts(render_state.adapter.clone(), render_state.device.clone(), render_state.queue.clone());
        let wake = ctx.clone();
        let tasks = session.tasks().to_vec();
        let polled = Polled::new(bundle, Storage, gpu, tasks, session.lab(), move || wake.request_repaint())?;
        let mut page = Self {
            session,
            polled,
            shown: Shown::default(),
            heat_map: None,
            picked: transfer::Picked::default(),
            notice: None,
            bench: url::param(&query, "bench").map(|_| Bench::default()),
            window: Default::default(),
            still: Still::default(),
        };
        page.polled.carry_out(&mut page.session);
        Ok(page)
    }

    /// The whole page; what it shows goes into `status` too.
    fn ui(&mut self, ui: &mut egui::Ui, render_state: &egui_wgpu::RenderState, status: &mut Status) {
        let ctx = ui.ctx().clone();
        let mut events = self.polled.poll();
        let picked: Vec<_> = self.picked.borrow_mut().drain(..).collect();
        for (name, bytes) in picked {
            self.notice = Some(match archive::unpack(&name, &bytes) {
                Ok(unpacked) => {
                    events.push(Event::FilesChanged);
                    self.polled.take(&name, &unpacked)
                }
                Err(e) => e,
            });
        }

        if let Some(bench) = &mut self.bench {
            // The page's own work first (its first pictures, the live verdicts), which would
            // share the GPU with the frames timed.
            let idle = self.polled.idle();
            if idle {
                let scene = self.session.scene().clone();
                let gpu = self.polled.gpu().clone();
                // The bench wakes the page only for its own steps: a failure here ends it.
                let wake = ctx.clone();
                let wake = move || wake.request_repaint();
                match self.polled.executor().pairs().get(self.session.task().task.scene.clone(), || Ok(scene.clone())) {
                    Ok([_, reference]) => {
                        if let Some(after) = bench.step(reference, &scene, self.session.time(), &gpu, wake) {
                            ctx.request_repaint_after(after);
                        }
                    }
                    Err(e) => bench.error = Some(e),
                }
            }
            status.bench = Some((bench.results.clone(), bench.error.clone(), bench.done()));
            if !idle {
                ctx.request_repaint_after(Duration::from_millis(50));
            }
        }
        let mut shell = PageShell {
            polled: &mut self.polled,
            textures: self.shown.textures(self.heat_map.as_ref()),
            status,
            notice: &mut self.notice,
            picked: &self.picked,
        };
        let layout = self.window.show(ui, &self.session, &mut shell, &mut events);
        events.extend(self.polled.typed());
        let clear = clear_color(&ctx.global_style().visuals);
        status.still = self.still.paint(&ctx, render_state, &layout.panels, clear);
        status.place(layout);

        if self.session.handle_all(events) {
            ctx.request_repaint();
        }
        self.polled.carry_out(&mut self.session);
        // Opening a task opens its file in the editor.
        self.polled.files_mut().follow(&self.session.task().task);
        if let Some(d) = self.polled.update_difference(&mut self.session) {
            widgets::HeatMap::show(&mut self.heat_map, &ctx, &d.heat_map, d.heat, d.frame);
        }
        // Without both pictures (another lab opened, its code not drawn) there is no difference.
        if self.polled.pictures().iter().any(Option::is_none) {
            self.heat_map = None;
        }
        self.shown.register(render_state, self.polled.pictures());
        if self.session.busy() {
            ctx.request_repaint();
        }
        if let Some(soon) = self.polled.wake_in() {
            ctx.request_repaint_after(soon);
        }
        self.publish(status);
    }

    /// What the page shows, for scripts: the session's state and the driver's.
    fn publish(&self, status: &mut Status) {
        let polled = &self.polled;
        let progress = polled.progress();
        status.session = self.session.summary();
        status.compiles = progress.compiles;
        status.draws = progress.draws;
        status.drawn_compile = progress.drawn_compile;
        status.shown = progress.shown;
        status.draw_ms = progress.draw_ms;
        status.compile_ms = progress.compile_ms;
        status.frame_error = polled.frame_error().map(str::to_owned);
        status.abandoned = polled.abandoned();
        status.files_key = Some(polled.files().key());
        status.device_lost = polled.gpu().lost();
        status.notice = self.notice.clone();
        status.difference = match &self.heat_map {
            Some(widgets::HeatMap { heat: widgets::Heat::Flip(mean), frame: draw, .. }) => Some((*mean, *draw)),
            _ => None,
        };
    }
}

/// What the page adds to the shared window, from the page's state beside the session.
struct PageShell<'a> {
    polled: &'a mut Polled<Storage>,
    textures: widgets::Textures,
    status: &'a mut Status,
    notice: &'a mut Option<String>,
    picked: &'a transfer::Picked,
}

impl widgets::Shell for PageShell<'_> {
    fn textures(&self) -> widgets::Textures {
        self.textures
    }

    fn instructions(&self, path: &str) -> Result<String, String> {
        self.polled.bundle().text(&format!("tasks/{path}")).map_err(|e| e.to_string())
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
                let files = archive::pack(&self.polled.submission());
                *self.notice = Some(match transfer::download(name, &files, "application/zip") {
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
        let executor = self.polled.executor();
        let line = match (executor.live_progress(), executor.diagnosing()) {
            (Some((arrived, all)), _) => format!("live verdicts: {arrived} of {all} tasks judged"),
            (None, true) => "looking for a known mistake that gives these pictures…".to_owned(),
            (None, false) => "live verdicts: every task, once your edit has settled".to_owned(),
        };
        ui.add(egui::Label::new(line).truncate());
        widgets::function_links(ui, session, self.polled.files_mut());
    }

    /// The page's own notices, outside the canvas: a lost device draws nothing more here,
    /// and code that stalled the browser is not drawn (its diagnostics would be stale).
    fn notices(&mut self, ui: &mut egui::Ui) -> bool {
        let red = egui::Color32::from_rgb(230, 90, 80);
        if let Some(why) = self.polled.gpu().lost() {
            ui.colored_label(red, format!("The browser lost the graphics device ({why}). Your files are kept."));
        }
        if let Some(e) = self.polled.frame_error() {
            ui.colored_label(red, e);
        }
        if self.polled.abandoned() {
            ui.colored_label(
                red,
                "This code did not finish drawing when the page last ran it (a loop that never ends \
                 stalls the browser's GPU). It is kept here but not drawn: change it to draw it again.",
            );
        }
        !self.polled.abandoned()
    }

    /// A download.
    fn save_screenshot(&mut self, name: &str, png: &[u8]) -> Result<String, String> {
        transfer::download(name, png, "image/png").map(|()| format!("as the download {name}"))
    }

    /// The lab's files as tabs, and the open one in the editor, its diagnostics marked.
    fn editor(&mut self, ui: &mut egui::Ui, session: &Session) {
        let edited = widgets::files_editor(ui, session, self.polled.files_mut());
        let status = &mut *self.status;
        status.tabs = edited.tabs.into_iter().map(|(name, rect)| (name, status::rect(rect))).collect();
        status.editor = Some(status::rect(edited.rect));
        let (name, text) = self.polled.files_mut().open_file();
        status.open_file = Some((name.to_owned(), text.len()));
        if edited.changed {
            self.polled.keep_open_file();
        }
    }
}
