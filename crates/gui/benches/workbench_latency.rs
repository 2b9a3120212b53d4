//! The workbench as a student runs it, timed end to end: the whole app in a test harness
//! (the window's UI without painting it), the student's folder watched, the render worker and
//! the live verdicts' checker running as they do in the window.
//!
//! - **Edit-to-pixels**: a save of the shadow lab's `shadow.wgsl` → the watcher → the UI's
//!   next frame → compile → render → the new picture in the app. Each edit is a text never
//!   compiled before, as a student's is; the live verdicts run after each frame, as they do
//!   in the window, so the next save may land while they grade.
//! - **Dragging the time slider**: frames per second while each frame's time moves on, in each
//!   compare mode (chosen with its toolbar button).
//! - **The parameters panel** (where the workbench has one): the time slider dragged with the
//!   panel open, the bias slider dragged, and with "How wrong" on, how long after a change of
//!   the bias its measurement against exact visibility appears, and the bias slider dragged
//!   while measuring; then in the environment lab, how long after a change of the cube-face
//!   size its measurement against 16 samples a pixel appears.
//!
//! `edit_latency` times the worker alone, with the breakdown; this one times the path through
//! the app, which is what the student waits for. It drives the app only through what a user
//! has (a save, the toolbar, the time slider), so the same file runs against older versions
//! of the workbench, to compare them in one session.
//!
//! `cargo bench -p shadelab --bench workbench_latency [-- --edits N]`.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::{CompareMode, Options, Workbench};
use shadelab_render::workspace_root;
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The shortest time between two of the app's frames: a 60 Hz display's.
const REFRESH: Duration = Duration::from_micros(16_667);

/// When the app next wants a frame, kept as eframe keeps it: the earliest repaint asked for,
/// by the UI itself or by a worker's wake-up, each with its delay.
#[derive(Clone, Default)]
struct Repaints(Arc<Mutex<Option<Instant>>>);

impl Repaints {
    fn watch(&self, ctx: &egui::Context) {
        let repaints = self.clone();
        ctx.set_request_repaint_callback(move |info| repaints.ask(info.delay));
    }

    /// A repaint `delay` from now; input (a click, a drag) asks for one at once.
    fn ask(&self, delay: Duration) {
        let at = Instant::now() + delay;
        let mut next = self.0.lock().unwrap();
        *next = Some(next.map_or(at, |next| next.min(at)));
    }

    /// Whether a repaint is due now; it is then taken.
    fn take_due(&self) -> bool {
        let mut next = self.0.lock().unwrap();
        let due = next.is_some_and(|at| at <= Instant::now());
        if due {
            *next = None;
        }
        due
    }
}

/// The app in its harness, run frame by frame as eframe runs it.
struct App<'a> {
    harness: Harness<'a, Option<Workbench>>,
    repaints: Repaints,
    last_frame: Instant,
}

impl App<'_> {
    /// Runs the app's frames when they are due until `done` holds of it; the time it took.
    fn until(&mut self, what: &str, within: Duration, mut done: impl FnMut(&Workbench) -> bool) -> Duration {
        let started = Instant::now();
        loop {
            if self.repaints.take_due() || self.last_frame.elapsed() > Duration::from_secs(1) {
                // A frame waits for the display's next refresh.
                std::thread::sleep(REFRESH.saturating_sub(self.last_frame.elapsed()));
                self.last_frame = Instant::now();
                self.harness.step();
                if self.harness.state().as_ref().is_some_and(&mut done) {
                    return started.elapsed();
                }
            }
            assert!(started.elapsed() < within, "no {what} within {within:?}");
            std::thread::sleep(Duration::from_micros(200));
        }
    }

    /// Runs the app's frames that fall due for `time`.
    fn idle(&mut self, time: Duration) {
        let started = Instant::now();
        while started.elapsed() < time {
            if self.repaints.take_due() {
                std::thread::sleep(REFRESH.saturating_sub(self.last_frame.elapsed()));
                self.last_frame = Instant::now();
                self.harness.step();
            }
            std::thread::sleep(Duration::from_micros(200));
        }
    }

    fn state(&self) -> &Workbench {
        self.harness.state().as_ref().expect("made in the first frame")
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut edits = 30;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--edits" => edits = args.next().and_then(|n| n.parse().ok()).expect("--edits N"),
            "--bench" => {}
            other => panic!("unknown argument {other}"),
        }
    }
    let root = workspace_root();
    let scratch = std::env::temp_dir().join(format!("shadelab-workbench-latency-{}", std::process::id()));
    let shaders = scratch.join("shaders");
    for lab in ["shadow", "envmap", "filtering", "normalmap"] {
        let from = root.join("solutions").join(lab);
        let Ok(files) = std::fs::read_dir(&from) else { continue };
        std::fs::create_dir_all(shaders.join(lab)).unwrap();
        for file in files.flatten() {
            std::fs::copy(file.path(), shaders.join(lab).join(file.file_name())).unwrap();
        }
    }
    let options = Options {
        root: root.clone(),
        shaders: shaders.clone(),
        task: Some("shadow-2.4".into()),
        compare: CompareMode::SideBySide,
        watchdog: Duration::from_secs(60),
    };
    // Made in the first frame on the harness's context, as eframe makes it on its own: the
    // workers wake the app through it.
    let harness = Harness::builder().with_size(egui::vec2(1280.0, 800.0)).build_ui_state(
        move |ui, app: &mut Option<Workbench>| {
            app.get_or_insert_with(|| Workbench::new(ui.ctx(), options.clone()).unwrap()).ui(ui)
        },
        None,
    );
    let repaints = Repaints::default();
    repaints.watch(&harness.ctx);
    let mut app = App { harness, repaints, last_frame: Instant::now() };
    app.until("the first picture", Duration::from_secs(120), |a| a.student_image().is_some());
    // The window lays out, the pictures are drawn again at its size, the live verdicts run:
    // the bench starts once no new frame has come for a second.
    let mut last = (app.state().frame_id(), Instant::now());
    app.until("a resting window", Duration::from_secs(300), |a| {
        if a.frame_id() != last.0 {
            last = (a.frame_id(), Instant::now());
        }
        last.1.elapsed() > Duration::from_secs(1)
    });
    let size = app.state().student_image().map(|p| p.dimensions()).unwrap();
    println!(
        "the shadow lab in the workbench (a 1280x800 window: pictures of {}x{}; frames when asked for, at most 60 a second)",
        size.0, size.1
    );

    edit_to_pixels(&mut app, &root, &shaders, edits);
    for mode in CompareMode::ALL {
        drag_time(&mut app, mode);
    }
    parameters(&mut app);
    drop(app);
    let _ = std::fs::remove_dir_all(&scratch);
}

fn edit_to_pixels(app: &mut App<'_>, root: &Path, shaders: &Path, edits: usize) {
    let file = shaders.join("shadow/shadow.wgsl");
    let original = std::fs::read_to_string(root.join("solutions/shadow/shadow.wgsl")).unwrap();
    let nonce = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos() % 1_000_000_007;
    let mut samples = Vec::new();
    for edit in 1..=edits {
        let before = app.state().student_image().cloned();
        // A change every lit pixel shows, in a text no earlier run wrote (Mesa keeps compiled
        // shaders on disk by their text; a student's edit is always new to it).
        let text = original.replacen(
            "return ambient + shadow_coeff",
            &format!("return ambient * {:.5} + shadow_coeff * {nonce}.0 / {nonce}.0", 1.5 + edit as f64 * 0.001),
            1,
        );
        assert_ne!(text, original, "the edit changes the file");
        std::fs::write(&file, text).unwrap();
        let took = app.until("new picture after the save", Duration::from_secs(60), |a| {
            a.student_image().is_some_and(|p| Some(p) != before.as_ref())
        });
        samples.push(took);
        // A student's next save comes a moment later, while the live verdicts may still run.
        app.idle(Duration::from_millis(300));
    }
    samples.sort();
    let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize].as_secs_f64() * 1e3;
    println!("edit-to-pixels, {edits} saves: p50 {:.1} ms, p95 {:.1} ms, best {:.1} ms", at(0.5), at(0.95), at(0.0));
}

/// Frames per second while the time slider moves, in `mode`.
fn drag_time(app: &mut App<'_>, mode: CompareMode) {
    const FRAMES: usize = 40;
    app.harness.get_by_label(mode.label()).click();
    app.repaints.ask(Duration::ZERO);
    let mut time = 1.0;
    let next_frame = |app: &mut App<'_>, time: f64| {
        let last = app.state().frame_id();
        app.harness.state_mut().as_mut().expect("made in the first frame").set_time(time);
        app.repaints.ask(Duration::ZERO);
        app.until("frame", Duration::from_secs(60), |a| a.frame_id() != last);
    };
    next_frame(app, time);
    let started = Instant::now();
    for _ in 0..FRAMES {
        time += 0.02;
        next_frame(app, time);
    }
    let seconds = started.elapsed().as_secs_f64();
    println!(
        "  time slider dragged, {:<13} {:.1} frames per second ({:.1} ms a frame)",
        format!("{}:", mode.label()),
        FRAMES as f64 / seconds,
        seconds * 1e3 / FRAMES as f64
    );
}

/// The parameters panel's cost: the time slider with the panel open, the bias slider dragged,
/// and the measurement's delay after a change and its cost while dragging.
fn parameters(app: &mut App<'_>) {
    use egui::accesskit::Role;
    if app.harness.query_by_label("Parameters").is_none() {
        println!("the parameters panel: this workbench has none");
        return;
    }
    app.harness.get_by_label("Parameters").click();
    app.repaints.ask(Duration::ZERO);
    app.idle(Duration::from_millis(300));
    println!("the parameters panel open:");
    drag_time(app, CompareMode::SideBySide);
    // The bias from the lab's 0.001 up and back, 40 frames, each waited for.
    let biases: Vec<f64> = (0..40).map(|i| 0.001 * 1.05f64.powi(if i < 20 { i } else { 40 - i })).collect();
    let drag_bias = |app: &mut App<'_>, what: &str| {
        let started = Instant::now();
        for &bias in &biases {
            let last = app.state().frame_id();
            app.harness.get_by_role_and_label(Role::Slider, "depth bias").set_value_accesskit(bias);
            app.repaints.ask(Duration::ZERO);
            app.until("frame", Duration::from_secs(60), |a| a.frame_id() != last);
        }
        let seconds = started.elapsed().as_secs_f64();
        let fps = biases.len() as f64 / seconds;
        println!("  bias slider dragged, {what}: {fps:.1} frames per second ({:.1} ms a frame)", 1e3 / fps);
    };
    drag_bias(app, "not measuring");

    app.harness.get_by_label("How wrong: against exact visibility").click();
    app.repaints.ask(Duration::ZERO);
    app.until("the first measurement", Duration::from_secs(120), measured);
    let (p50, p95) = changes_measured(app, |app, i| {
        let bias = if i % 2 == 0 { 0.0004 } else { 0.002 };
        app.harness.get_by_role_and_label(Role::Slider, "depth bias").set_value_accesskit(bias + i as f64 * 1e-6);
    });
    println!("  a change of the bias to its measurement shown, 10 changes: p50 {p50:.1} ms, p95 {p95:.1} ms");
    drag_bias(app, "measuring");

    // The environment lab, still measuring: the face size between 256² and the lab's 1024².
    if app.harness.query_by_label("envmap").is_none() {
        return;
    }
    app.harness.get_by_label("envmap").click();
    app.repaints.ask(Duration::ZERO);
    app.until("the environment lab measured", Duration::from_secs(120), measured);
    let (p50, p95) = changes_measured(app, |app, i| {
        let size = if i % 2 == 0 { "256" } else { "1024" };
        app.harness.get_by_label(size).scroll_to_me();
        app.idle(Duration::from_millis(300));
        app.harness.get_by_label(size).click();
    });
    println!(
        "the environment lab, measuring: a change of the face size to its measurement shown, 10 changes: \
         p50 {p50:.1} ms, p95 {p95:.1} ms"
    );
}

/// Whether the picture on screen is measured.
fn measured(a: &Workbench) -> bool {
    a.session().settled() && matches!(a.session().measurement(), Some((_, Ok(_), true)))
}

/// Ten changes made by `change` (given the change's number), each timed from the change until
/// the measurement of its picture is shown: p50 and p95 in milliseconds.
fn changes_measured(app: &mut App<'_>, mut change: impl FnMut(&mut App<'_>, usize)) -> (f64, f64) {
    let mut samples = Vec::new();
    for i in 0..10 {
        let last = app.state().frame_id();
        change(app, i);
        app.repaints.ask(Duration::ZERO);
        let took = app.until("the measurement of the new picture", Duration::from_secs(60), |a| {
            a.frame_id() != last && measured(a)
        });
        samples.push(took);
        app.idle(Duration::from_millis(200));
    }
    samples.sort();
    let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize].as_secs_f64() * 1e3;
    (at(0.5), at(0.95))
}
