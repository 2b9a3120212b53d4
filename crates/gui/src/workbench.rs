//! The native driver of the workbench's [`Session`]: it carries the session's effects out on
//! the render worker and the checker (each a thread with its own device), reports their news
//! back as events, turns the file watcher's saves into events, and gives up on a worker whose
//! command outlasts the watchdog. What is drawn is in `panels.rs`, mostly the shared UI.

use crate::watcher::{self, Watcher};
use shadelab_effects::worker::{Activity, Event as News, Folders, Images, Worker};
use shadelab_grade::manifest::{LoadedTask, load_tasks};
use shadelab_render::CompareMode;
use shadelab_render::inspect::Comparison;
use shadelab_workbench::{Effect, Event, Session};
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

/// Rendering is on the CPU here: cap the viewport's pixel count.
pub(crate) const MAX_RENDER_SIZE: [u32; 2] = [720, 540];
/// How long a compile or a frame may take before the watchdog gives up on it: a frame takes
/// 10–60 ms here and a first compile up to a second, so 5 s means a shader that loops for
/// very long. Grading takes longer, so checks get ten times as much.
pub const WATCHDOG: Duration = Duration::from_secs(5);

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
    pub(crate) session: Session,
    pub(crate) options: Options,
    /// Frame, reload and difference figures in the toolbar (off for reproducible snapshots).
    pub readouts: bool,
    worker: Worker,
    /// A second worker, with its own device, that grades the lab's tasks after every
    /// compile, so the task list's verdicts never hold up the pictures.
    checker: Worker,
    /// A save the file watcher saw.
    saves: Receiver<()>,
    _watcher: Option<Watcher>,
    /// The pictures and their heat map on screen: FLIP's, or while the camera moves the
    /// colour difference of each pair.
    pub(crate) textures: shadelab_widgets::ReadBack,
    pub(crate) last_frame: Option<Images>,
    pub(crate) window: shadelab_widgets::Window,
}

impl Workbench {
    pub fn new(ctx: &egui::Context, options: Options) -> Result<Self, String> {
        let tasks = load_tasks(&options.root.join("tasks")).map_err(|e| e.to_string())?;
        let mut session = Session::new(tasks, options.task.as_deref(), options.compare).map_err(|e| match e {
            shadelab_workbench::SessionError::NoTasks => {
                format!("no tasks in {}", options.root.join("tasks").display())
            }
            e => e.to_string(),
        })?;
        let folders = Folders { root: options.root.clone(), shaders: options.shaders.clone() };
        match std::fs::read_to_string(folders.views()) {
            Ok(text) => session.handle(Event::ViewsKept(shadelab_workbench::views_from_json(&text))),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => session.handle(Event::ViewsKept(Err(format!("{}: {e}", folders.views().display())))),
        }
        let wake = ctx.clone();
        let worker = Worker::spawn(folders.clone(), move || wake.request_repaint());
        let wake = ctx.clone();
        let checker = Worker::spawn(folders, move || wake.request_repaint());
        let (saved, saves) = channel();
        let wake = ctx.clone();
        let watcher = watcher::watch(&options.shaders, move || {
            let _ = saved.send(());
            wake.request_repaint();
        })
        .map_err(|e| log::warn!("{e}; saves will not reload"))
        .ok();
        let mut app = Self {
            session,
            options,
            readouts: true,
            worker,
            checker,
            saves,
            _watcher: watcher,
            textures: Default::default(),
            last_frame: None,
            window: Default::default(),
        };
        app.carry_out(ctx);
        Ok(app)
    }

    /// The session the workbench shows.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// Hands `event` to the session (as a click or a key would).
    pub fn handle(&mut self, event: Event) {
        self.session.handle(event);
    }

    /// Moves the animation to `time` seconds (the time slider).
    pub fn set_time(&mut self, time: f64) {
        self.handle(Event::Time(time));
    }

    /// Whether a rendered frame is on screen (and which request made it).
    pub fn frame_id(&self) -> Option<u64> {
        self.last_frame.as_ref().map(|f| f.frame)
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
        self.last_frame.as_ref().and_then(|f| f.pictures.whole_student())
    }

    /// The reference's picture of the last frame, whole (none while the camera moves in the
    /// student's view or the wipe).
    pub fn reference_image(&self) -> Option<&image::RgbaImage> {
        self.last_frame.as_ref().and_then(|f| f.pictures.whole_reference())
    }

    /// The pinned pixel's values, once they have come.
    pub fn inspection(&self) -> Option<&Result<Comparison, String>> {
        self.session.inspector().and_then(|i| i.comparison.as_ref())
    }

    pub fn task(&self) -> &LoadedTask {
        self.session.task()
    }

    /// Where the camera stands (world space).
    pub fn camera_position(&self) -> [f64; 3] {
        self.session.camera().position.into()
    }

    /// Takes the workers' news and the watcher's saves as the session's events, gives up on a
    /// stalled worker, and carries out what the session asks for.
    pub(crate) fn update(&mut self, ctx: &egui::Context) {
        while self.saves.try_recv().is_ok() {
            self.session.handle(Event::FilesChanged);
        }
        self.receive(ctx);
        self.watchdog();
        self.carry_out(ctx);
    }

    /// Sends what the session asks for to the workers: the live verdicts to the checker, the
    /// rest to the render worker.
    pub(crate) fn carry_out(&mut self, ctx: &egui::Context) {
        for effect in self.session.effects() {
            match effect {
                Effect::CheckLab { .. } => self.checker.send(effect),
                effect => self.worker.send(effect),
            }
        }
        if self.session.busy() {
            ctx.request_repaint();
        }
        if self.worker.busy().is_some() || self.checker.busy().is_some() {
            // Keep the watchdog looking while a worker is busy.
            ctx.request_repaint_after(Duration::from_millis(250));
        }
    }

    /// The workers' news, as events; the pictures go into the textures egui shows.
    fn receive(&mut self, ctx: &egui::Context) {
        while let Ok(news) = self.checker.events.try_recv() {
            // The checker's failures are of the live verdicts, which the task list shows as
            // not judged yet; its pictures are none of the window's.
            if let News::Session(answer @ Event::LabChecked(_)) = news {
                self.session.handle(answer);
            }
        }
        while let Ok(news) = self.worker.events.try_recv() {
            let event = match news {
                News::Session(event) => event,
                News::Frame(images) => {
                    self.textures.show(ctx, &images.pictures, self.session.size());
                    let event = Event::Drawn {
                        frame: images.frame,
                        student: images.pictures.student.is_some(),
                        reference: images.pictures.reference.is_some(),
                        whole: images.pictures.parts.is_none(),
                    };
                    self.last_frame = Some(*images);
                    event
                }
                News::Difference(difference) => {
                    self.textures.show_difference(ctx, &difference.heat_map, difference.heat, difference.frame);
                    let Some(event) = difference.event(difference.frame) else { continue };
                    event
                }
            };
            self.session.handle(event);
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
            self.session.handle(Event::Stalled { doing: activity.describe(), seconds: elapsed.as_secs_f64() });
        }
        if let Some((elapsed, activity)) = self.checker.busy()
            && elapsed > limit(activity)
        {
            self.checker.restart();
            self.session.handle(Event::CheckerStalled);
        }
    }
}
