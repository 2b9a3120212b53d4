//! The session's effects carried out in an event loop that must never wait (the browser's):
//! the page's driver. Each frame the page asks [`Polled::poll`] for the news, hands the
//! session its events, and lets [`Polled::carry_out`] do what the session asks; the pictures
//! are drawn into the renderers' own targets, which the page shows as they are.
//!
//! Everything comes from the student bundle ([`Bundle`]) and what the page keeps across
//! visits from a [`Store`] (the browser's storage), so this runs natively too: its tests
//! drive it on lavapipe with a store in memory.

use crate::{Difference, Executor, PendingDifference};
use shadelab_grade::archive::Unpacked;
use shadelab_grade::bundle::Bundle;
use shadelab_grade::manifest::LoadedTask;
use shadelab_render::assets::MemoryAssets;
use shadelab_render::shader::Diagnostic;
use shadelab_render::{ColourTarget, CompareMode, Gpu, Lab, Scene, wgpu};
use shadelab_workbench::{Effect, Event, Files, Frame, Session};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use web_time::{Duration, Instant};

/// What the page keeps across visits: the student's files, their saved views, and the note of
/// code whose first frame is on the GPU ([`DRAWING`]).
pub trait Store: Clone + Send + 'static {
    /// The text kept under `key`, if any.
    fn load(&self, key: &str) -> Option<String>;
    /// Keeps `text` under `key`; false when it was refused (storage full or off).
    fn save(&self, key: &str, text: &str) -> bool;
    fn remove(&self, key: &str);
}

/// The key a lab file is kept under.
pub fn file_key(lab: Lab, file: &str) -> String {
    format!("shadelab/shaders/{}/{file}", lab.name())
}

/// Where the student's code whose first frame is on the GPU is noted, until the GPU says it
/// has finished: a note still there when the page starts again means that frame never
/// finished (a shader that does not end stalls the browser's GPU, which loses the device or
/// the tab), and the code is then not drawn again until the student changes it.
pub const DRAWING: &str = "shadelab/drawing";

/// Where the saved views are kept (`shadelab_workbench::views_to_json`).
pub const VIEWS: &str = "shadelab/views";

/// How soon the page looks again for news it is waiting for.
const SOON: Duration = Duration::from_millis(16);

/// The page's driver: the executor on the page's device, the open lab's files, and what the
/// pictures on screen are of.
pub struct Polled<S> {
    bundle: Bundle,
    store: S,
    gpu: Gpu,
    /// Per scene file (the manifest's path) the student's renderer and the reference's, the
    /// checkers, and the readings and checks under way.
    executor: Executor<String, MemoryAssets>,
    /// Wakes the page: the GPU's word that a frame is on the canvas comes in a callback.
    wake: Arc<dyn Fn() + Send + Sync>,
    /// The open lab's files as the student has them.
    files: Files,
    /// The latest pictures: each renderer's own colour target.
    pictures: [Option<wgpu::Texture>; 2],
    /// Both pictures on their way back for their difference, of a draw (see `draws`).
    difference: Option<PendingDifference>,
    /// The draw the last difference handed out is of.
    difference_of: Option<u64>,
    /// A failure that is not the student's text (the device's, the storage's).
    frame_error: Option<String>,
    /// The student's code last compiled has not been drawn yet: its first frame is watched
    /// (see [`DRAWING`]).
    first_frame: bool,
    /// The kept code's first frame never finished when the page last ran it, so it is not
    /// drawn until the student changes it.
    abandoned: bool,
    /// The lab opened on such code: the session's first compile of it is not carried out.
    skip_compile: bool,
    counts: Counts,
    /// The last draw whose frame the GPU has finished, the page's painting of it included.
    on_canvas: Arc<AtomicU64>,
    /// A draw whose frame (painted after this frame's UI) is not watched yet.
    unwatched: Option<u64>,
    /// The live verdicts were asked for, and start once the latest draw is on the canvas and
    /// the student has paused: their renders share the GPU's queue with the pictures, and a
    /// student waits for the pictures first.
    live_waiting: bool,
    /// The page waits for news of the GPU, seen at this frame's poll or while the difference
    /// comes back: it runs again soon (see [`Polled::wake_in`]).
    waiting: bool,
    /// The GPU's word that work is done comes by itself, and wakes the page (a browser's
    /// WebGPU): the page need not draw frames to hear it.
    word_wakes: bool,
    last_tick: Instant,
}

/// How far the pictures are, for the page's status.
#[derive(Clone, Copy, Debug, Default)]
pub struct Progress {
    /// Compiles of the student's files so far (each settled edit is one).
    pub compiles: u64,
    /// Frames in which the pictures were drawn.
    pub draws: u64,
    /// The compile whose code the pictures last drawn show.
    pub drawn_compile: u64,
    /// The last draw whose frame the GPU has finished, the page's own painting included.
    pub shown: u64,
    /// Milliseconds the last draw of both pictures took on the CPU (encoding and submit).
    pub draw_ms: f64,
    /// Milliseconds the last compile of the student's files took (into the scene shown).
    pub compile_ms: f64,
}

/// What [`Progress`] counts but the canvas: the page's own steps, kept as they happen.
#[derive(Clone, Copy, Debug, Default)]
struct Counts {
    compiles: u64,
    draws: u64,
    drawn_compile: u64,
    draw_ms: f64,
    compile_ms: f64,
}

impl<S: Store> Polled<S> {
    /// The driver of `bundle`'s `tasks` on `gpu`, the files of `lab` open as `store` keeps
    /// them. Pictures are drawn into 8-bit targets: they are only shown, and SwiftShader pays
    /// for a sample's bytes in every sample.
    pub fn new(
        bundle: Bundle,
        store: S,
        gpu: Gpu,
        tasks: Vec<LoadedTask>,
        lab: Lab,
        wake: impl Fn() + Send + Sync + 'static,
    ) -> Result<Self, String> {
        let pack = bundle.reference().map_err(|e| e.to_string())?;
        let executor = Executor::new(&gpu, bundle.assets(), tasks, pack, &bundle.labs(), ColourTarget::Display)?;
        let files = open(&bundle, &store, lab)?;
        let word_wakes = gpu.adapter.get_info().backend == wgpu::Backend::BrowserWebGpu;
        let mut polled = Self {
            bundle,
            store,
            gpu,
            executor,
            wake: Arc::new(wake),
            files,
            pictures: [None, None],
            difference: None,
            difference_of: None,
            frame_error: None,
            first_frame: false,
            abandoned: false,
            skip_compile: false,
            counts: Counts::default(),
            on_canvas: Arc::default(),
            unwatched: None,
            live_waiting: false,
            waiting: false,
            word_wakes,
            last_tick: Instant::now(),
        };
        polled.note_abandoned();
        Ok(polled)
    }

    /// The news since the last frame: the inspector's readings, the checks' verdicts, a
    /// rested edit, a failed compile's errors once the text has settled. The page's last
    /// frame was painted before this one's UI runs: once the GPU has done all submitted so
    /// far, its draw is on the canvas.
    pub fn poll(&mut self) -> Vec<Event> {
        let passed = std::mem::replace(&mut self.last_tick, Instant::now()).elapsed();
        if let Some(draw) = self.unwatched.take() {
            let (shown, wake) = (Arc::clone(&self.on_canvas), Arc::clone(&self.wake));
            self.gpu.queue.on_submitted_work_done(move || {
                shown.fetch_max(draw, Ordering::Relaxed);
                wake();
            });
        }
        // On WebGPU the word wakes the page; elsewhere it comes only with a poll (natively) or a
        // later submission (WebGL2), so the page runs frames until it has it.
        self.waiting = !self.word_wakes && !self.drawn_shown();
        // The edit's clock first: the frame woken when the text settles is the one that starts
        // the live verdicts, when the draw's word came before it; the frame woken by the word
        // compiles a key that waited for it.
        let rested = self.files.rest(passed, self.drawn_shown());
        // Waiting live verdicts start once the latest draw is on the canvas and the student
        // has paused: renders of code they are typing would hold up their next edit's pictures.
        if self.live_waiting && self.drawn_shown() && self.files.settled() {
            self.live_waiting = false;
            if let Err(e) = self.files.student().and_then(|student| self.executor.check_lab(&student)) {
                self.frame_error = Some(e);
            }
        }
        let mut events = self.executor.poll();
        self.waiting |= self.executor.under_way();
        if rested {
            events.push(Event::FilesChanged);
        }
        if let Some(diagnostics) = self.files.settled_failure() {
            events.push(Event::Compiled(Err(diagnostics)));
        }
        events.push(Event::Tick(passed.as_secs_f64()));
        events
    }

    /// The edit of this frame's UI when it is due at once (typed after the text had settled,
    /// or while nothing was being drawn: see [`Files::rest`]): told after the UI that made it,
    /// it is compiled and drawn in the same frame rather than the next.
    pub fn typed(&mut self) -> Option<Event> {
        self.files.rest(Duration::ZERO, self.drawn_shown()).then_some(Event::FilesChanged)
    }

    /// When the page must run again by itself: soon while it waits for the GPU, or when an
    /// edit will have rested. What is waited for is what this frame's poll found under way:
    /// the readings and checks, and the word that the last draw is on the canvas where that
    /// word needs the page to run (natively, and on WebGL2, where it comes only with a later
    /// submission). On WebGPU the word wakes the page, and no frames are run meanwhile: on
    /// SwiftShader each costs the GPU process as much as one that draws the pictures, and a
    /// key pressed meanwhile would queue behind it. The frame after a draw is run in any case:
    /// it asks for the word, once the draw's painting has been submitted.
    pub fn wake_in(&self) -> Option<Duration> {
        let asking = self.unwatched.is_some();
        (self.waiting || asking).then_some(SOON).into_iter().chain(self.files.rests_in()).min()
    }

    /// Carries out what `session` asks for, and what the answers ask for in turn (a compile
    /// asks for a frame, a frame for the live verdicts).
    pub fn carry_out(&mut self, session: &mut Session) {
        loop {
            let effects = session.effects();
            if effects.is_empty() {
                return;
            }
            for effect in effects {
                // The session's scene is its frames' (the open task's, or the view's it jumped to).
                match effect {
                    Effect::Compile { lab, scene } => {
                        if lab != self.files.lab() {
                            match open(&self.bundle, &self.store, lab) {
                                Ok(files) => self.open_lab(files),
                                Err(e) => {
                                    self.frame_error = Some(e);
                                    continue;
                                }
                            }
                        }
                        // A failure of text the student is still typing is held (see `Files::answer`).
                        let compiled = self.compile(&scene, session.scene());
                        if let Some(result) = compiled.and_then(|result| self.files.answer(result)) {
                            session.handle(Event::Compiled(result));
                        }
                    }
                    Effect::Render(frame) => {
                        let event = self.draw(session.scene(), &frame);
                        session.handle(event);
                    }
                    Effect::Inspect { pixel, frame } => {
                        let scene = session.scene();
                        self.executor.inspect(frame.scene, || Ok(scene.clone()), &frame.request, pixel);
                    }
                    Effect::Check { id, task } => self.executor.check(id, &task, |_| self.files.student()),
                    Effect::CheckLab { .. } => self.live_waiting = true,
                    Effect::KeepViews(json) => {
                        if !self.store.save(VIEWS, &json) {
                            let why = "the browser would not keep your saved views (its storage is full or off)";
                            session.handle(Event::ViewsNotKept(why.into()));
                        }
                    }
                    Effect::Measure(frame) => {
                        let scene = session.scene();
                        self.executor.measure_later(frame.id, frame.scene, || Ok(scene.clone()), &frame.request);
                    }
                }
            }
        }
    }

    /// Keeps the difference of the pictures up to date while `session` shows it: once both
    /// pictures have come back (the copy starts when they are drawn anew), FLIP of the two.
    /// One copy is under way at a time, so a moving picture is caught up with, not queued
    /// behind. The difference that has arrived, whose news the session has been handed when
    /// it is of the pictures on screen.
    pub fn update_difference(&mut self, session: &mut Session) -> Option<Difference> {
        if session.compare() != CompareMode::Difference {
            self.difference = None;
            return None;
        }
        let mut arrived = None;
        if let Some(pending) = &self.difference {
            if !pending.is_ready(&self.gpu) {
                self.waiting = true;
                return None;
            }
            let pending = self.difference.take().expect("checked above");
            match pending.take() {
                Ok(d) => {
                    self.difference_of = Some(d.frame);
                    if let Some(news) = d.event(session.frame()).filter(|_| d.frame == self.counts.draws) {
                        session.handle(news);
                    }
                    arrived = Some(d);
                }
                Err(e) => self.frame_error = Some(e),
            }
        }
        let draws = self.counts.draws;
        if self.difference_of != Some(draws)
            && let [Some(student), Some(reference)] = &self.pictures
        {
            self.difference = Some(PendingDifference::new(&self.gpu, student, reference, draws));
            self.waiting = true;
        }
        arrived
    }

    /// The latest pictures, the student's and the reference's (none yet, or the student's not
    /// drawn: see [`Self::abandoned`]).
    pub fn pictures(&self) -> &[Option<wgpu::Texture>; 2] {
        &self.pictures
    }

    /// The open lab's files.
    pub fn files(&self) -> &Files {
        &self.files
    }

    /// The open lab's files, for the editor to change.
    pub fn files_mut(&mut self) -> &mut Files {
        &mut self.files
    }

    /// Keeps the open file's text (after an edit); a store's refusal becomes the page's
    /// error.
    pub fn keep_open_file(&mut self) {
        let lab = self.files.lab();
        let (name, text) = self.files.open_file();
        if !self.store.save(&file_key(lab, name), text) {
            self.frame_error = Some("the browser would not keep your edit (its storage is full or off)".into());
        }
    }

    /// Takes `unpacked` (an upload) as the student's files: kept, and the open lab's put in
    /// the editor (the caller hands the session the change). What it did, in words.
    pub fn take(&mut self, name: &str, unpacked: &Unpacked) -> String {
        let mut refused = false;
        for (lab, file, text) in &unpacked.files {
            refused |= !self.store.save(&file_key(*lab, file), text);
            if *lab == self.files.lab() {
                self.files.replace(file, text);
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

    /// Every lab's files as the student has them: the open lab's from the editor, the
    /// others' as kept, or the handout's.
    pub fn submission(&self) -> Vec<(Lab, String, String)> {
        let mut files = Vec::new();
        for lab in self.bundle.labs() {
            for name in lab.files() {
                let open = (lab == self.files.lab()).then(|| self.files.text(name)).flatten();
                let text = match open {
                    Some(text) => Some(text.to_owned()),
                    None => self.store.load(&file_key(lab, name)).or_else(|| self.bundle.handout(lab, name).ok()),
                };
                if let Some(text) = text {
                    files.push((lab, (*name).to_owned(), text));
                }
            }
        }
        files
    }

    pub fn bundle(&self) -> &Bundle {
        &self.bundle
    }

    pub fn executor(&mut self) -> &mut Executor<String, MemoryAssets> {
        &mut self.executor
    }

    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    pub fn progress(&self) -> Progress {
        let Counts { compiles, draws, drawn_compile, draw_ms, compile_ms } = self.counts;
        let shown = self.on_canvas.load(Ordering::Relaxed);
        Progress { compiles, draws, drawn_compile, shown, draw_ms, compile_ms }
    }

    /// A failure of the last draw or compile that is not the student's text.
    pub fn frame_error(&self) -> Option<&str> {
        self.frame_error.as_deref()
    }

    /// The kept code did not finish its first frame when the page last ran it: it is kept
    /// but not drawn until the student changes it.
    pub fn abandoned(&self) -> bool {
        self.abandoned
    }

    /// Nothing of the page's own is under way that would share the GPU: no check or
    /// reading, no live verdicts waiting, the latest pictures on the canvas.
    pub fn idle(&self) -> bool {
        !self.executor.under_way() && !self.live_waiting && self.drawn_shown()
    }

    fn drawn_shown(&self) -> bool {
        self.on_canvas.load(Ordering::Relaxed) >= self.counts.draws
    }

    /// Opens another lab's files: its pictures are drawn anew by the compile that follows.
    fn open_lab(&mut self, files: Files) {
        self.files = files;
        self.pictures = [None, None];
        self.difference = None;
        self.live_waiting = false;
        self.first_frame = false;
        self.note_abandoned();
    }

    /// Whether the open lab's code is the code noted at a first frame that never finished.
    fn note_abandoned(&mut self) {
        self.abandoned = self.store.load(DRAWING).is_some_and(|noted| noted == self.files.key());
        self.skip_compile = self.abandoned;
    }

    /// Compiles the student's files into the renderer of the scene at `file` (made when
    /// missing; other scenes draw them once they are shown): the result, or `None` when the
    /// code kept from a stalled first frame is not to be compiled until the student changes
    /// it. On failure the last good shaders keep drawing.
    fn compile(&mut self, file: &str, scene: &Scene) -> Option<Result<Duration, Vec<Diagnostic>>> {
        if std::mem::take(&mut self.skip_compile) {
            return None;
        }
        let started = Instant::now();
        let result = self.files.shader_set().and_then(|set| {
            self.executor.compile(set, file.to_owned(), || Ok(scene.clone())).unwrap_or_else(|e| {
                self.frame_error = Some(e);
                Ok(())
            })
        });
        self.first_frame |= result.is_ok();
        self.abandoned = false;
        self.counts.compiles += 1;
        self.counts.compile_ms = started.elapsed().as_secs_f64() * 1e3;
        // Live verdicts of code the student has since changed would mislead.
        self.live_waiting = false;
        Some(result.map(|()| started.elapsed()))
    }

    /// Draws both pictures of `frame` into the renderers' targets, which hold display values:
    /// what the page shows needs no copy or conversion.
    fn draw(&mut self, scene: &Scene, frame: &Frame) -> Event {
        let started = Instant::now();
        self.frame_error = None;
        // The first frame of newly compiled code is noted until the GPU has done it.
        let watched = std::mem::take(&mut self.first_frame);
        if watched {
            self.store.save(DRAWING, &self.files.key());
        }
        let abandoned = self.abandoned;
        let mut failure = None;
        match self.executor.pairs().get(frame.scene.clone(), || Ok(scene.clone())) {
            Ok(renderers) => {
                for (side, renderer) in renderers.iter_mut().enumerate() {
                    if side == 0 && abandoned {
                        continue;
                    }
                    match renderer.draw(&frame.request) {
                        Ok(picture) => self.pictures[side] = Some(picture.clone()),
                        Err(e) => failure = Some(e.to_string()),
                    }
                }
            }
            Err(e) => failure = Some(e),
        }
        if watched {
            // A lost device may also answer that its work is done: the note stays then.
            let (gpu, store) = (self.gpu.clone(), self.store.clone());
            self.gpu.queue.on_submitted_work_done(move || {
                if gpu.lost().is_none() {
                    store.remove(DRAWING);
                }
            });
        }
        let counts = &mut self.counts;
        counts.draws += 1;
        counts.drawn_compile = counts.compiles;
        counts.draw_ms = started.elapsed().as_secs_f64() * 1e3;
        self.unwatched = Some(counts.draws);
        match failure {
            Some(e) => {
                self.frame_error = Some(e.clone());
                Event::DrawFailed(e)
            }
            None => Event::Drawn { frame: frame.id, student: !abandoned, reference: true, whole: true },
        }
    }
}

/// `lab`'s files as `store` keeps them, or the handout's.
fn open(bundle: &Bundle, store: &impl Store, lab: Lab) -> Result<Files, String> {
    let files = lab.files().iter().map(|name| {
        let kept = store.load(&file_key(lab, name));
        let text = kept.map_or_else(|| bundle.handout(lab, name).map_err(|e| e.to_string()), Ok)?;
        Ok(((*name).to_owned(), text))
    });
    Ok(Files::new(lab, files.collect::<Result<_, String>>()?))
}
