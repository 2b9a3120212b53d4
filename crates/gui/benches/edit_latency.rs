//! Edit-to-pixels latency: from writing a shader file to a frame rendered with it, through the
//! workbench's own path (file watcher → render worker reload → render), 50 edits at 480x360
//! and at 800x600, each size alone and with the workbench's live-status grading running on
//! its second worker (started after each frame, as the workbench starts it, so the next save
//! lands while it grades). Every edit is a text never compiled before, as a student's is.
//! Prints the median and p95 and where the time goes: the watcher (quiet time and settle
//! check), the compile (naga and pipeline creation), the render (lavapipe compiles the new
//! shaders to machine code at their first draw); and when the FLIP difference follows.
//!
//! `cargo bench -p shadelab --bench edit_latency`.

use shadelab::watcher;
use shadelab_effects::worker::{Event, Folders, Worker};
use shadelab_render::{CompareMode, Shown};
use shadelab_render::{Lab, RenderRequest, Scene, workspace_root};
use shadelab_workbench::{Effect, Event as News, Frame};
use std::path::Path;
use std::time::{Duration, Instant};

const EDITS: usize = 50;

fn main() {
    let root = workspace_root();
    let dir = std::env::temp_dir().join(format!("shadelab-latency-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("shadow")).unwrap();
    for name in ["light.wgsl", "shadow.wgsl"] {
        std::fs::copy(root.join("solutions/shadow").join(name), dir.join("shadow").join(name)).unwrap();
    }
    println!(
        "edit-to-pixels, shadow lab, {EDITS} edits each (watcher: {} ms quiet + {} ms settle)",
        watcher::DEBOUNCE.as_millis(),
        watcher::SETTLE.as_millis()
    );
    println!(
        "{:<8} {:<8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10}",
        "size", "grading", "p50 ms", "p95 ms", "watch ms", "compile", "render", "+FLIP ms"
    );
    for size in [[480, 360], [800, 600]] {
        for grading in [false, true] {
            run(&root, &dir, size, grading);
        }
    }
    println!("\ncamera moving (the next frame asked for as each arrives, as the workbench does while dragging):");
    for viewport in [[480, 360], [800, 600]] {
        for mode in CompareMode::ALL {
            drag(&root, viewport, mode);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Medians of one run's parts, in milliseconds.
struct Sample {
    total: Duration,
    watch: Duration,
    compile: Duration,
    render: Duration,
    difference: Duration,
}

fn run(root: &Path, dir: &Path, size: [u32; 2], grading: bool) {
    let scene_path = root.join("tasks/scenes/shadow.json");
    let scene = Scene::load(&scene_path).unwrap();
    let shadow = Lab::from_name("shadow").unwrap();
    let folders = Folders { root: root.to_owned(), shaders: dir.to_owned() };
    let worker = Worker::spawn(folders.clone(), || {});
    let checker = Worker::spawn(folders, || {});
    let sender = worker.sender();
    let compile = move || Effect::Compile { lab: shadow, scene: "scenes/shadow.json".into() };
    let _watcher = watcher::watch(dir, move || sender.send(compile())).unwrap();
    let job = |id| {
        let request = RenderRequest::new(&scene, size[0], size[1], 2.0);
        Effect::Render(Frame { id, scene: "scenes/shadow.json".into(), request, shown: Shown::Both })
    };
    let wait = |what: &str, accept: &mut dyn FnMut(&Event) -> bool| loop {
        match worker.events.recv_timeout(Duration::from_secs(60)) {
            Ok(e) if accept(&e) => return Instant::now(),
            Ok(Event::Session(News::DrawFailed(e))) => panic!("{e}"),
            Ok(_) => {}
            Err(_) => panic!("timed out waiting for {what}"),
        }
    };
    // Warm up: renderers, reference, first compile, the grader's first check.
    worker.send(compile());
    worker.send(job(0));
    wait("the first frame", &mut |e| matches!(e, Event::Difference(_)));
    if grading {
        checker.send(Effect::CheckLab { lab: shadow });
        while !matches!(checker.events.recv_timeout(Duration::from_secs(120)), Ok(Event::Session(News::LabChecked(_))))
        {
        }
    }

    // Every run edits the reference's file afresh.
    let file = dir.join("shadow/shadow.wgsl");
    let original = std::fs::read_to_string(root.join("solutions/shadow/shadow.wgsl")).unwrap();
    let nonce = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos() % 1_000_000_007
        + u128::from(size[0])
        + u128::from(grading);
    let mut samples = Vec::new();
    for edit in 1..=EDITS {
        // A change every pixel shows: the ambient term half as strong again, a little
        // differently each time, in a text no earlier run wrote (Mesa keeps compiled shaders
        // on disk by their text; a student's edit is always new to it).
        let text = original.replacen(
            "return ambient + shadow_coeff",
            &format!("return ambient * {:.5} + shadow_coeff * {nonce}.0 / {nonce}.0", 1.5 + edit as f64 * 0.0001),
            1,
        );
        let started = Instant::now();
        std::fs::write(&file, text).unwrap();
        let mut compile = Duration::ZERO;
        let loaded = wait("the reload", &mut |e| match e {
            Event::Session(News::Compiled(Ok(d))) => {
                compile = *d;
                true
            }
            _ => false,
        });
        worker.send(job(edit as u64));
        let framed = wait("the frame", &mut |e| matches!(e, Event::Frame(f) if f.frame == edit as u64));
        if grading {
            // As the workbench does: the lab's live status, graded after the frame.
            checker.send(Effect::CheckLab { lab: shadow });
        }
        let differenced = wait("the difference", &mut |e| matches!(e, Event::Difference(d) if d.frame == edit as u64));
        samples.push(Sample {
            total: framed - started,
            watch: (loaded - started).saturating_sub(compile),
            compile,
            render: framed - loaded,
            difference: differenced - framed,
        });
        // A student's next save comes a moment later, while the grading may still run.
        std::thread::sleep(Duration::from_millis(100));
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let part = |f: fn(&Sample) -> Duration, q: f64| {
        let mut v: Vec<Duration> = samples.iter().map(f).collect();
        v.sort();
        ms(v[((v.len() - 1) as f64 * q).round() as usize])
    };
    println!(
        "{:<8} {:<8} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>10.1}",
        format!("{}x{}", size[0], size[1]),
        if grading { "running" } else { "idle" },
        part(|s| s.total, 0.5),
        part(|s| s.total, 0.95),
        part(|s| s.watch, 0.5),
        part(|s| s.compile, 0.5),
        part(|s| s.render, 0.5),
        part(|s| s.difference, 0.5),
    );
}

/// Frames per second through the worker while the camera moves, 4x MSAA, in a compare mode
/// as the workbench asks for it in a `viewport` of that size: side by side two pictures of
/// half its width, the wipe (its line in the middle) the part of each on screen, the others
/// whole pictures, the student's alone, the reference's alone or both (the difference: the
/// colour difference of each pair follows its frame, FLIP's heat map once the camera rests).
/// The rest of the pair and FLIP are left while frames follow.
fn drag(root: &Path, viewport: [u32; 2], mode: CompareMode) {
    const FRAMES: u64 = 60;
    let scene_path = root.join("tasks/scenes/shadow.json");
    let scene = Scene::load(&scene_path).unwrap();
    let shadow = Lab::from_name("shadow").unwrap();
    let worker = Worker::spawn(Folders { root: root.to_owned(), shaders: root.join("solutions") }, || {});
    worker.send(Effect::Compile { lab: shadow, scene: "scenes/shadow.json".into() });
    let size = [viewport[0] / mode.pictures_across(), viewport[1]];
    let job = |id: u64| {
        let mut request = RenderRequest::new(&scene, size[0], size[1], 2.0);
        let mut camera = scene.camera.clone();
        let angle = id as f64 * 0.01;
        let [x, y, z] = camera.position;
        camera.position = [x * angle.cos() - z * angle.sin(), y, x * angle.sin() + z * angle.cos()];
        request.camera = Some(camera);
        Frame { id, scene: "scenes/shadow.json".into(), request, shown: mode.shown(0.5, size[0]) }
    };
    let frame = |id: u64| {
        worker.send(Effect::Render(job(id)));
        loop {
            match worker.events.recv_timeout(Duration::from_secs(60)) {
                Ok(Event::Frame(f)) if f.frame == id => return,
                Ok(Event::Session(News::DrawFailed(e))) => panic!("{e}"),
                Ok(_) => {}
                Err(_) => panic!("no frame"),
            }
        }
    };
    frame(0);
    let started = Instant::now();
    for id in 1..=FRAMES {
        frame(id);
    }
    let seconds = started.elapsed().as_secs_f64();
    println!(
        "  {}x{}, 4x MSAA, {:<13} {:.1} frames per second ({:.1} ms a frame)",
        viewport[0],
        viewport[1],
        format!("{}:", mode.label()),
        FRAMES as f64 / seconds,
        seconds * 1e3 / FRAMES as f64
    );
}
