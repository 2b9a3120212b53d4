//! The render worker: a thread with its own device that compiles shaders, renders the
//! student's and the reference's pictures and runs the grader's checks, so the UI thread never
//! waits on the GPU — a slow or endless shader cannot freeze the window.
//!
//! Two faults are survived here. A lost device is replaced and the command retried on the new
//! one. A command that runs too long cannot be interrupted (a CPU adapter has no preemption),
//! so the UI's watchdog reads [`Worker::busy`] and calls [`Worker::restart`]: a new thread
//! with a new device takes the commands, and the stuck one is abandoned; whatever it sends
//! when it finishes goes nowhere.
//!
//! A [`Worker`] dropped stops its threads and waits for them, the abandoned ones too (for a
//! while): a process must not exit while a thread is inside the driver, whose exit handlers
//! tear it down under that thread (lavapipe's LLVM crashed so at the test binaries' exit).

use crate::{Difference, Executor, ToMeasure};
use shadelab_grade::Submission;
use shadelab_grade::manifest::load_tasks;
use shadelab_grade::reference::Reference;
use shadelab_render::shader::{Diagnostic, ShaderSet};
use shadelab_render::{ColourTarget, Gpu, Lab, Pictures, Scene, Shown};
use shadelab_workbench::{Effect, Frame};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// A frame's pictures: those it shows, or the whole pair once the camera rests.
#[derive(Clone)]
pub struct Images {
    pub frame: u64,
    pub pictures: Pictures,
    /// The [`Worker::generation`] of the thread that drew them.
    pub worker: u64,
}

impl Images {
    /// The whole pair's colour difference, the difference view's while the camera moves.
    fn colour_difference(&self) -> Option<Difference> {
        let (student, reference) = self.pictures.whole_student().zip(self.pictures.whole_reference())?;
        Some(Difference::colour(self.frame, reference, student))
    }
}

/// What the worker sends back for the session's effects it was given.
pub enum Event {
    /// The session's own news: a compile's result, a reading, Check's and the live verdicts'
    /// reports, a measurement, a failure, a lost device (replaced, and the effect carried out
    /// again on the new one).
    Session(shadelab_workbench::Event),
    /// A frame's shown pictures; when that was not the whole pair, a second `Frame` of the
    /// same frame brings the pair once the camera rests.
    Frame(Box<Images>),
    /// How the pair differs: sent after the pictures, which are what a student waits for
    /// after a save (FLIP takes about as long as a render).
    Difference(Box<Difference>),
}

/// What the worker is doing, for the watchdog.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Activity {
    Loading,
    Rendering,
    Checking,
    Inspecting,
}

impl Activity {
    pub fn describe(self) -> &'static str {
        match self {
            Activity::Loading => "compiling your shaders",
            Activity::Rendering => "rendering",
            Activity::Checking => "checking",
            Activity::Inspecting => "inspecting a pixel",
        }
    }
}

type Busy = Arc<Mutex<Option<(Instant, Activity)>>>;

/// Where the worker finds what it works with.
#[derive(Clone, Debug)]
pub struct Folders {
    /// The checkout: `tasks/`, `assets/` and the reference.
    pub root: PathBuf,
    /// The student's files, laid out like `shaders/`.
    pub shaders: PathBuf,
}

impl Folders {
    /// The file the saved views are kept in, beside the student's folder.
    pub fn views(&self) -> PathBuf {
        self.shaders.parent().unwrap_or(Path::new(".")).join("shadelab-views.json")
    }
}

pub struct Worker {
    /// Shared with every [`EffectSender`], so a restart redirects them too.
    effects: Arc<Mutex<Sender<Effect>>>,
    pub events: Receiver<Event>,
    busy: Busy,
    folders: Folders,
    wake: Arc<dyn Fn() + Send + Sync>,
    generation: u64,
    /// Every thread started, the current one last, each with the flag that stops it.
    threads: Vec<Thread>,
}

/// A worker thread, and the flag that asks it to stop at the next step it can stop at.
struct Thread {
    stop: Arc<AtomicBool>,
    handle: JoinHandle<()>,
}

/// How long a dropped [`Worker`] waits for the threads the watchdog abandoned: each is stuck in
/// a command that ends (llvmpipe ends every loop), but perhaps only after a long time.
const ABANDONED_WAIT: Duration = Duration::from_secs(30);

impl Worker {
    /// Starts the thread; `wake` is called after every event (the UI's repaint request).
    pub fn spawn(folders: Folders, wake: impl Fn() + Send + Sync + 'static) -> Self {
        let wake: Arc<dyn Fn() + Send + Sync> = Arc::new(wake);
        let (effects, events, busy, thread) = start(folders.clone(), Arc::clone(&wake), 0);
        Self {
            effects: Arc::new(Mutex::new(effects)),
            events,
            busy,
            folders,
            wake,
            generation: 0,
            threads: vec![thread],
        }
    }

    /// Hands the worker one of the session's effects to carry out.
    pub fn send(&self, effect: Effect) {
        if let Ok(effects) = self.effects.lock() {
            let _ = effects.send(effect);
        }
    }

    /// A handle for other threads (a file watcher) to send effects with.
    pub fn sender(&self) -> EffectSender {
        EffectSender(Arc::clone(&self.effects))
    }

    /// How long the current effect has run, and what it is; `None` when idle.
    pub fn busy(&self) -> Option<(Duration, Activity)> {
        self.busy.lock().ok().and_then(|b| b.map(|(since, what)| (since.elapsed(), what)))
    }

    /// How many times [`Worker::restart`] replaced the thread: 0 for the first. Each thread
    /// stamps its pictures with its generation ([`Images::worker`]), so a picture that an
    /// abandoned thread finished late is told apart from its replacement's: on a fast machine
    /// the stalled frame may end within any time bound, and the watchdog's test reads this.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Abandons the thread (stuck in an effect) for a new one with a new device. The new
    /// one starts with no student shaders: the next compile brings them.
    pub fn restart(&mut self) {
        self.generation += 1;
        let (effects, events, busy, thread) = start(self.folders.clone(), Arc::clone(&self.wake), self.generation);
        if let Ok(mut current) = self.effects.lock() {
            *current = effects;
        }
        self.events = events;
        self.busy = busy;
        if let Some(stuck) = self.threads.last() {
            stuck.stop.store(true, Ordering::Relaxed);
        }
        self.threads.retain(|t| !t.handle.is_finished());
        self.threads.push(thread);
    }
}

impl Drop for Worker {
    /// Stops the threads and waits for them: the current one stops after the render it is in,
    /// an abandoned one when its stuck command ends, which is waited for 30 s at most.
    fn drop(&mut self) {
        if let Ok(mut current) = self.effects.lock() {
            *current = channel().0;
        }
        for thread in &self.threads {
            thread.stop.store(true, Ordering::Relaxed);
        }
        let Some(current) = self.threads.pop() else { return };
        let _ = current.handle.join();
        let deadline = Instant::now() + ABANDONED_WAIT;
        while self.threads.iter().any(|t| !t.handle.is_finished()) && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// The worker thread and its channels.
fn start(
    folders: Folders,
    wake: Arc<dyn Fn() + Send + Sync>,
    generation: u64,
) -> (Sender<Effect>, Receiver<Event>, Busy, Thread) {
    let (effects, inbox) = channel();
    let (outbox, events) = channel();
    let busy: Busy = Arc::new(Mutex::new(None));
    let state_busy = Arc::clone(&busy);
    let stop = Arc::new(AtomicBool::new(false));
    let stopped = Arc::clone(&stop);
    let handle = std::thread::Builder::new()
        .name("shadelab render".into())
        // naga's front end recurses; the default 2 MiB is what the shader limits were sized for,
        // more keeps a margin for the worker's own frames.
        .stack_size(16 << 20)
        .spawn(move || {
            let send = |event| {
                let _ = outbox.send(event);
                wake();
            };
            let (measure, measurer) = measurer(folders.root.join("assets"), outbox.clone(), Arc::clone(&wake));
            match Gpu::headless() {
                Ok(gpu) => {
                    State { generation, measure: Some(measure), stop: stopped, ..State::new(gpu, folders, state_busy) }
                        .run(inbox, &send)
                }
                Err(e) => {
                    drop(measure);
                    send(news(shadelab_workbench::Event::DrawFailed(e.to_string())));
                }
            }
            // Its sender went with the state: it ends after the measurement it is in.
            let _ = measurer.join();
        })
        .expect("a thread can be spawned");
    (effects, events, busy, Thread { stop, handle })
}

/// The thread that casts a measurement's rays: it takes the newest pictures sent, measures
/// them and sends the answer.
fn measurer(
    assets: PathBuf,
    outbox: Sender<Event>,
    wake: Arc<dyn Fn() + Send + Sync>,
) -> (Sender<(u64, ToMeasure)>, JoinHandle<()>) {
    let (measure, measures) = channel::<(u64, ToMeasure)>();
    let handle = std::thread::Builder::new()
        .name("shadelab measure".into())
        .spawn(move || {
            while let Ok(first) = measures.recv() {
                let (frame, pictures) = measures.try_iter().last().unwrap_or(first);
                let result = pictures.measure(&assets).map(Box::new);
                let _ = outbox.send(news(shadelab_workbench::Event::Measured { frame, result }));
                wake();
            }
        })
        .expect("a thread can be spawned");
    (measure, handle)
}

#[derive(Clone)]
pub struct EffectSender(Arc<Mutex<Sender<Effect>>>);

impl EffectSender {
    pub fn send(&self, effect: Effect) {
        if let Ok(effects) = self.0.lock() {
            let _ = effects.send(effect);
        }
    }
}

/// How long after a frame the worker waits for the UI's next request before it computes the
/// frame's difference: the UI asks for the next frame as soon as one arrives while the
/// camera moves.
const FOLLOW_UP: Duration = Duration::from_millis(40);

struct State {
    folders: Folders,
    gpu: Gpu,
    /// Per scene (its manifest path) the student's renderer and the reference's, and the
    /// checkers, once the checkout's reference and tasks are read.
    executor: Option<Executor<String, PathBuf>>,
    /// The last compile's lab and scene: compiled again on a new device.
    loaded: Option<(Lab, String)>,
    busy: Busy,
    /// How long after a frame a next request means the camera moves on ([`FOLLOW_UP`]).
    follow_up: Duration,
    /// The worker's [`Worker::generation`], stamped on its pictures.
    generation: u64,
    /// Where a measurement's pictures go to have their rays cast.
    measure: Option<Sender<(u64, ToMeasure)>>,
    /// Set when the worker is dropped or abandoned: the thread ends at the next step it can.
    stop: Arc<AtomicBool>,
}

impl State {
    fn new(gpu: Gpu, folders: Folders, busy: Busy) -> Self {
        Self {
            folders,
            gpu,
            executor: None,
            loaded: None,
            busy,
            follow_up: FOLLOW_UP,
            generation: 0,
            measure: None,
            stop: Arc::default(),
        }
    }

    fn run(mut self, inbox: Receiver<Effect>, send: &dyn Fn(Event)) {
        use shadelab_workbench::Event::{Checked, Compiled, DrawFailed, Inspected, ViewsNotKept};
        // An effect that arrived while a difference was pending, taken first next time.
        let mut next = None;
        while let Some(first) = next.take().or_else(|| inbox.recv().ok()) {
            if self.stop.load(Ordering::Relaxed) {
                return;
            }
            // Only the newest frame, live verdicts and measurement matter; compiles and
            // checks run in order.
            let mut latest_frame = None;
            let mut latest_lab_check = None;
            let mut latest_measure = None;
            for effect in std::iter::once(first).chain(inbox.try_iter()) {
                match effect {
                    Effect::Render(frame) => latest_frame = Some(frame),
                    Effect::CheckLab { lab } => latest_lab_check = Some(lab),
                    Effect::Measure(frame) => latest_measure = Some(frame),
                    Effect::Compile { lab, scene } => {
                        match self.on_device(Activity::Loading, send, |s| s.load(lab, &scene)) {
                            Ok(loaded) => send(news(Compiled(loaded))),
                            Err(e) => send(news(DrawFailed(e))),
                        }
                    }
                    Effect::Check { id, task } => {
                        let checked = self.on_device(Activity::Checking, send, |s| {
                            let stop = Arc::clone(&s.stop);
                            let shaders = s.folders.shaders.clone();
                            let executor = s.executor()?;
                            executor.check(id, &task, |lab| student(&shaders, lab));
                            Ok(executor.wait_unless(&stop))
                        });
                        answer(checked, send, |e| Checked { id, result: Err(e) });
                    }
                    Effect::KeepViews(json) => {
                        if let Err(why) = keep(&self.folders.views(), &json) {
                            send(news(ViewsNotKept(why)));
                        }
                    }
                    Effect::Inspect { frame, pixel } => {
                        let inspected = self.on_device(Activity::Inspecting, send, |s| {
                            let stop = Arc::clone(&s.stop);
                            let scene = s.scene_path(&frame.scene);
                            let executor = s.executor()?;
                            executor.inspect(frame.scene.clone(), || load_scene(&scene), &frame.request, pixel);
                            Ok(executor.wait_unless(&stop))
                        });
                        answer(inspected, send, |e| Inspected { pixel, comparison: Err(e) });
                    }
                }
            }
            let rendered = latest_frame.as_ref().map(|frame| frame.id);
            if let Some(frame) = latest_frame {
                match self.on_device(Activity::Rendering, send, |s| s.render(&frame, frame.shown)) {
                    Ok(shown) => {
                        send(Event::Frame(Box::new(shown.clone())));
                        // While the camera moves, the next frame's request follows at once:
                        // the rest of the pair and the difference would be stale before they
                        // were done, so they wait, and the frames come as fast as they render.
                        match inbox.recv_timeout(self.follow_up) {
                            Ok(Effect::Render(newer)) => {
                                if let (Shown::Difference, Some(difference)) = (frame.shown, shown.colour_difference())
                                {
                                    send(Event::Difference(Box::new(difference)));
                                }
                                next = Some(Effect::Render(newer));
                            }
                            other => {
                                next = other.ok();
                                self.finish_pair(&frame, shown, send);
                            }
                        }
                    }
                    Err(e) => send(news(DrawFailed(e))),
                }
            }
            if let Some(frame) = latest_measure {
                // A measurement's renders would hold up the next frame: while the camera or a
                // slider moves, the next request comes within the follow-up time, and the
                // measurement would be of a stale picture (the session asks again for the
                // next picture the camera rests on).
                let newer = next.take().or_else(|| inbox.recv_timeout(self.follow_up).ok());
                let stale = matches!(newer, Some(Effect::Render(_))) || rendered.is_some_and(|id| id > frame.id);
                next = newer;
                if !stale {
                    self.measure(&frame, send);
                }
            }
            if let Some(lab) = latest_lab_check {
                let checked = self.on_device(Activity::Checking, send, |s| {
                    let stop = Arc::clone(&s.stop);
                    let student = student(&s.folders.shaders, lab)?;
                    let executor = s.executor()?;
                    executor.check_lab(&student)?;
                    Ok(executor.wait_unless(&stop))
                });
                answer(checked, send, DrawFailed);
            }
        }
    }

    /// Runs `f` as `activity` (visible to the watchdog). When the device was lost meanwhile
    /// (which `f` may answer as a failure or in the events it returns), makes a new device,
    /// drops everything built on the old one and runs `f` once more.
    fn on_device<T, E>(
        &mut self,
        activity: Activity,
        send: &dyn Fn(Event),
        mut f: impl FnMut(&mut Self) -> Result<T, E>,
    ) -> Result<T, E> {
        self.set_busy(Some(activity));
        let mut result = f(self);
        if let Some(why) = self.gpu.lost() {
            match self.gpu.recreate() {
                Ok(gpu) => {
                    self.gpu = gpu;
                    self.executor = None;
                    if let Some((lab, scene)) = self.loaded.clone() {
                        // It compiled on the old device, or the renderers keep none of it.
                        let _ = self.load(lab, &scene);
                    }
                    send(news(shadelab_workbench::Event::DeviceLost(why)));
                    result = f(self);
                }
                Err(e) => send(news(shadelab_workbench::Event::DrawFailed(format!(
                    "the device was lost ({why}) and cannot be re-created: {e}"
                )))),
            }
        }
        self.set_busy(None);
        result
    }

    /// Draws what measuring `frame`'s pair needs and hands it to the measurer's thread (or
    /// answers why it cannot).
    fn measure(&mut self, frame: &Frame, send: &dyn Fn(Event)) {
        let pictures = self.on_device(Activity::Rendering, send, |s| {
            let scene = s.scene_path(&frame.scene);
            s.executor()?.to_measure(frame.scene.clone(), || load_scene(&scene), &frame.request)
        });
        let measure = self.measure.as_ref();
        let sent = pictures.and_then(|p| {
            measure.ok_or("nothing measures here")?.send((frame.id, p)).map_err(|_| "the measurer stopped".into())
        });
        if let Err(e) = sent {
            send(news(shadelab_workbench::Event::Measured { frame: frame.id, result: Err(e) }));
        }
    }

    fn set_busy(&self, activity: Option<Activity>) {
        if let Ok(mut busy) = self.busy.lock() {
            *busy = activity.map(|a| (Instant::now(), a));
        }
    }

    /// The scene file of a manifest path (relative to `tasks/`).
    fn scene_path(&self, scene: &str) -> PathBuf {
        self.folders.root.join("tasks").join(scene)
    }

    /// Compiles the student's files of `lab` into the renderer of `scene`, which other scenes
    /// of the lab draw once they are asked for (see [`shadelab_render::Pairs`]): how long it
    /// took, or the diagnostics (the last good code keeps drawing). `Err` when there is no
    /// renderer to compile for.
    fn load(&mut self, lab: Lab, scene: &str) -> Result<Result<Duration, Vec<Diagnostic>>, String> {
        let started = Instant::now();
        self.loaded = Some((lab, scene.to_owned()));
        let code = match lab.load(&self.folders.shaders) {
            Ok(code) => code,
            Err(d) => return Ok(Err(d)),
        };
        let path = self.scene_path(scene);
        let compiled = self.executor()?.compile(code, scene.to_owned(), || load_scene(&path))?;
        Ok(compiled.map(|()| started.elapsed()))
    }

    /// The renderers and checkers, made the first time with the checkout's tasks and the
    /// reference of every lab.
    fn executor(&mut self) -> Result<&mut Executor<String, PathBuf>, String> {
        if self.executor.is_none() {
            let root = &self.folders.root;
            let tasks = load_tasks(&root.join("tasks")).map_err(|e| e.to_string())?;
            let pack = Reference::open(root).map_err(|e| e.to_string())?;
            // Float targets: their NaN shows in magenta (`FloatImage::to_rgba8`).
            let executor = Executor::new(&self.gpu, root.join("assets"), tasks, pack, Lab::ALL, ColourTarget::Float)?;
            self.executor = Some(executor);
        }
        Ok(self.executor.as_mut().expect("made above"))
    }

    /// The pictures of `frame` that `which` names, or their parts on screen.
    fn render(&mut self, frame: &Frame, which: Shown) -> Result<Images, String> {
        let scene = self.scene_path(&frame.scene);
        let pairs = self.executor()?.pairs();
        let pictures = pairs.pictures(&frame.scene, || load_scene(&scene), &frame.request, which)?;
        Ok(Images { frame: frame.id, pictures, worker: self.generation })
    }

    /// Renders what `shown` lacks of the whole pair, sends the pair when it was not whole,
    /// then the pair's difference.
    fn finish_pair(&mut self, frame: &Frame, shown: Images, send: &dyn Fn(Event)) {
        let pair = match shown.pictures.missing() {
            None => Some(shown.pictures),
            Some(missing) => match self.on_device(Activity::Rendering, send, |s| s.render(frame, missing)) {
                Ok(rest) => {
                    let pictures = shown.pictures.completed(rest.pictures);
                    let pair = Images { frame: frame.id, pictures, worker: self.generation };
                    send(Event::Frame(Box::new(pair.clone())));
                    Some(pair.pictures)
                }
                Err(e) => {
                    send(news(shadelab_workbench::Event::DrawFailed(e)));
                    None
                }
            },
        };
        if let Some(Pictures { student: Some(student), reference: Some(reference), .. }) = pair {
            // The worker waits for it with the cores otherwise idle: a band of rows on each.
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            send(Event::Difference(Box::new(Difference::flip(frame.id, &reference, &student, cores))));
        }
    }
}

/// Writes `text` to `path` whole or not at all: a new file renamed over the old, so that a
/// write cut short leaves the views kept before.
fn keep(path: &Path, text: &str) -> Result<(), String> {
    let fail = |e: std::io::Error| format!("the saved views could not be kept in {}: {e}", path.display());
    let new = path.with_extension("json.new");
    std::fs::write(&new, text).map_err(fail)?;
    std::fs::rename(&new, path).map_err(fail)
}

fn news(event: shadelab_workbench::Event) -> Event {
    Event::Session(event)
}

/// The student's files of `lab` in the folder `shaders`.
fn student(shaders: &Path, lab: Lab) -> Result<ShaderSet, String> {
    let submission = Submission::open(shaders).map_err(|e| e.to_string())?;
    submission.shader_set(lab).map_err(|d| format!("your files cannot be read: {}", d[0]))
}

/// Sends the executor's answers, or the answer `failed` makes of why there are none.
fn answer(
    answers: Result<Vec<shadelab_workbench::Event>, String>,
    send: &dyn Fn(Event),
    failed: impl FnOnce(String) -> shadelab_workbench::Event,
) {
    let answers = answers.unwrap_or_else(|e| vec![failed(e)]);
    answers.into_iter().for_each(|a| send(news(a)));
}

fn load_scene(path: &Path) -> Result<Scene, String> {
    Scene::load(path).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use shadelab_render::{RenderRequest, workspace_root};
    use shadelab_workbench::Heat;
    use std::cell::RefCell;

    fn folders(shaders: &str) -> Folders {
        let root = workspace_root();
        Folders { shaders: root.join(shaders), root }
    }

    fn frame(id: u64, scene: &Scene, size: [u32; 2], time: f64, shown: Shown) -> Frame {
        Frame {
            id,
            scene: "scenes/shadow.json".into(),
            request: RenderRequest::new(scene, size[0], size[1], time),
            shown,
        }
    }

    #[test]
    fn a_lost_device_is_replaced_and_the_render_retried() {
        let gpu = Gpu::headless().unwrap();
        let mut state = State::new(gpu.clone(), folders("solutions"), Busy::default());
        let scene = Scene::load(&workspace_root().join("tasks/scenes/envmap.json")).unwrap();
        let lab = Lab::from_name("envmap").unwrap();
        state.load(lab, "scenes/envmap.json").unwrap().expect("the reference compiles");
        let job = Frame {
            id: 1,
            scene: "scenes/envmap.json".into(),
            request: RenderRequest::new(&scene, 64, 48, 0.5),
            shown: Shown::Both,
        };
        let events = RefCell::new(Vec::new());
        let send = |e: Event| events.borrow_mut().push(e);

        let before = state.on_device(Activity::Rendering, &send, |s| s.render(&job, Shown::Both)).unwrap();
        gpu.device.destroy();
        let after = state.on_device(Activity::Rendering, &send, |s| s.render(&job, Shown::Both)).unwrap();
        let lost = |e: &Event| matches!(e, Event::Session(shadelab_workbench::Event::DeviceLost(_)));
        assert!(events.borrow().iter().any(lost), "the loss is reported");
        assert!(state.gpu.lost().is_none(), "a new device took over");
        assert_eq!(before.pictures.reference, after.pictures.reference, "the new device renders the same picture");
        assert_eq!(after.pictures.student, after.pictures.reference, "and the student's shaders were loaded again");
    }

    /// A dropped worker's threads have ended, the one in the middle of the live verdicts too:
    /// each holds the wake-up, which is then the test's alone.
    #[test]
    fn a_dropped_worker_has_stopped_its_threads() {
        let alive = Arc::new(());
        let held = Arc::clone(&alive);
        let worker = Worker::spawn(folders("solutions"), move || {
            let _ = &held;
        });
        let lab = Lab::from_name("shadow").unwrap();
        worker.send(Effect::Compile { lab, scene: "scenes/shadow.json".into() });
        worker.send(Effect::CheckLab { lab });
        // The check is under way once the compile is answered (the lab's checks take seconds).
        let compiled = worker.events.recv_timeout(Duration::from_secs(120)).expect("the compile's answer");
        assert!(matches!(compiled, Event::Session(shadelab_workbench::Event::Compiled(Ok(_)))));
        drop(worker);
        assert_eq!(Arc::strong_count(&alive), 1, "a thread of the dropped worker still runs");
    }

    /// While the camera moves only what the view shows is rendered; once it rests, the rest
    /// of the pair and its difference follow.
    #[test]
    fn the_pair_is_finished_when_no_newer_job_follows() {
        let worker = Worker::spawn(folders("solutions"), || {});
        let lab = Lab::from_name("shadow").unwrap();
        worker.send(Effect::Compile { lab, scene: "scenes/shadow.json".into() });
        let scene = Scene::load(&workspace_root().join("tasks/scenes/shadow.json")).unwrap();
        let job = |id, shown| Effect::Render(frame(id, &scene, [64, 48], id as f64, shown));
        let next = || worker.events.recv_timeout(Duration::from_secs(120)).expect("an event");
        let skip_loads = |mut e: Event| {
            while matches!(e, Event::Session(shadelab_workbench::Event::Compiled(_))) {
                e = next();
            }
            e
        };

        // Two jobs at once, as a moving camera sends them: only the newest is rendered.
        worker.send(job(1, Shown::Student));
        worker.send(job(2, Shown::Student));
        let Event::Frame(shown) = skip_loads(next()) else { panic!("a frame first") };
        assert_eq!(
            (shown.frame, shown.pictures.student.is_some(), shown.pictures.reference.is_none()),
            (2, true, true)
        );
        let Event::Frame(pair) = next() else { panic!("then the pair") };
        assert_eq!(pair.frame, 2);
        assert_eq!(pair.pictures.student, shown.pictures.student, "the shown picture is not rendered again");
        assert_eq!(pair.pictures.reference, pair.pictures.student, "the reference's own shaders draw the same");
        let Event::Difference(difference) = next() else { panic!("then the difference") };
        assert_eq!((difference.frame, difference.heat), (2, Heat::Flip(0.0)));

        // A job that shows both sends one frame, then its difference.
        worker.send(job(3, Shown::Both));
        let Event::Frame(both) = next() else { panic!("a frame") };
        assert!(both.pictures.student.is_some() && both.pictures.reference.is_some());
        assert!(matches!(next(), Event::Difference(d) if d.frame == 3));

        // The wipe: first the part of each picture on screen, at its place in the whole
        // picture, then the whole pair, which the parts match (the same shaders on both sides).
        worker.send(job(4, Shown::Split { at: 25 }));
        let Event::Frame(parts) = next() else { panic!("the parts") };
        let (student, reference) = (parts.pictures.student.clone().unwrap(), parts.pictures.reference.clone().unwrap());
        assert_eq!(parts.pictures.parts, Some([0, 24]));
        assert_eq!([student.dimensions(), reference.dimensions()], [(25, 48), (40, 48)]);
        assert!(
            parts.pictures.whole_student().is_none() && parts.pictures.whole_reference().is_none(),
            "parts are not whole"
        );
        let Event::Frame(pair) = next() else { panic!("then the whole pair") };
        assert!(pair.pictures.whole_reference().is_some());
        let whole = pair.pictures.whole_student().expect("whole pictures");
        let visibly_different = |part: &image::RgbaImage, column: u32| {
            part.enumerate_pixels()
                .filter(|(x, y, p)| {
                    let q = whole.get_pixel(column + x, *y);
                    p.0.iter().zip(q.0).any(|(a, b)| a.abs_diff(b) > 1)
                })
                .count()
        };
        // As the renderer's own test of a crop allows: at most 1 pixel in 200 at an edge.
        assert!(visibly_different(&student, 0) <= 25 * 48 / 200, "the student's part is its whole's left");
        assert!(visibly_different(&reference, 24) <= 40 * 48 / 200, "the reference's part is its whole's right");
        assert!(matches!(next(), Event::Difference(d) if d.frame == 4));
    }

    /// In the difference view, while the camera moves, each pair's colour difference follows
    /// its frame, so the view follows the camera; FLIP's heat map comes once it rests.
    #[test]
    fn a_moving_difference_view_gets_each_pairs_colour_difference() {
        let (commands, inbox) = channel();
        let (outbox, events) = channel();
        // The handout: no shadows, so its pictures differ from the reference's.
        let worker = std::thread::spawn(move || {
            let mut state = State::new(Gpu::headless().unwrap(), folders("shaders"), Busy::default());
            // Long enough that the test's next request always comes while the camera "moves";
            // closing the channel is the camera coming to rest.
            state.follow_up = Duration::from_secs(600);
            state.run(inbox, &|e| {
                let _ = outbox.send(e);
            });
        });
        let lab = Lab::from_name("shadow").unwrap();
        commands.send(Effect::Compile { lab, scene: "scenes/shadow.json".into() }).unwrap();
        let scene = Scene::load(&workspace_root().join("tasks/scenes/shadow.json")).unwrap();
        let job = |id: u64| Effect::Render(frame(id, &scene, [64, 48], 2.0 + id as f64, Shown::Difference));
        let next = || loop {
            match events.recv_timeout(Duration::from_secs(120)).expect("an event") {
                Event::Session(shadelab_workbench::Event::Compiled(_)) => continue,
                e => break e,
            }
        };

        commands.send(job(1)).unwrap();
        let Event::Frame(frame) = next() else { panic!("the frame first") };
        let (student, reference) = (frame.pictures.whole_student().unwrap(), frame.pictures.whole_reference().unwrap());
        commands.send(job(2)).unwrap();
        let Event::Difference(moving) = next() else { panic!("then its colour difference") };
        assert_eq!((moving.frame, moving.heat), (1, Heat::Colour));
        let same = shadelab_grade::metric::flip_colour(0.0);
        let mut differing = 0;
        for ((s, r), heat) in student.pixels().zip(reference.pixels()).zip(moving.heat_map.pixels()) {
            let equal = s.0[..3] == r.0[..3];
            assert_eq!(heat.0[..3] == same, equal, "black exactly where the pictures agree");
            differing += usize::from(!equal);
        }
        assert!(differing > 0, "the handout's pictures differ from the reference's");

        let Event::Frame(last) = next() else { panic!("the next frame") };
        assert_eq!(last.frame, 2);
        drop(commands);
        let Event::Difference(resting) = next() else { panic!("FLIP once the camera rests") };
        assert!(matches!(resting.heat, Heat::Flip(mean) if mean > 0.0), "{:?}", resting.heat);
        assert_eq!(resting.frame, 2);
        worker.join().unwrap();
    }
}
