//! Edit-to-pixels latency: from writing a shader file to a frame rendered with it, through the
//! workbench's own path (file watcher → render worker reload → render), 50 edits.
//!
//! `cargo bench -p shadelab --bench edit_latency`.

use shadelab::watcher;
use shadelab::worker::{Command, Event, Job, Worker};
use shadelab_render::{RenderRequest, Scene, workspace_root};
use std::time::{Duration, Instant};

const EDITS: usize = 50;

fn main() {
    let root = workspace_root();
    let dir = std::env::temp_dir().join(format!("shadelab-latency-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("shadow")).unwrap();
    for name in ["light.wgsl", "shadow.wgsl"] {
        std::fs::copy(root.join("solutions/shadow").join(name), dir.join("shadow").join(name)).unwrap();
    }
    let scene_path = root.join("tasks/scenes/shadow.json");
    let scene = Scene::load(&scene_path).unwrap();
    let worker = Worker::spawn(root.clone(), || {});
    let sender = worker.sender();
    let watched = dir.clone();
    let _watcher = watcher::watch(&dir, move || sender.send(Command::Load(watched.clone()))).unwrap();
    let job = |id| Job { id, scene_path: scene_path.clone(), request: RenderRequest::new(&scene, 480, 360, 2.0) };

    // Warm up: renderers, reference, first compile.
    worker.send(Command::Load(dir.clone()));
    worker.send(Command::Render(job(0)));
    let wait = |what: &str, accept: &dyn Fn(&Event) -> bool| loop {
        match worker.events.recv_timeout(Duration::from_secs(30)) {
            Ok(e) if accept(&e) => return,
            Ok(Event::Failed(e)) => panic!("{e}"),
            Ok(_) => {}
            Err(_) => panic!("timed out waiting for {what}"),
        }
    };
    wait("the first frame", &|e| matches!(e, Event::Frame(_)));

    let file = dir.join("shadow/shadow.wgsl");
    let original = std::fs::read_to_string(&file).unwrap();
    let mut latencies = Vec::new();
    for edit in 1..=EDITS {
        // A change that reaches the pixels: the ambient term scaled a little differently.
        let text = original.replacen(
            "return ambient + shadow_coeff",
            &format!("return ambient * {:.3} + shadow_coeff", 1.0 + edit as f64 * 0.001),
            1,
        );
        let started = Instant::now();
        std::fs::write(&file, text).unwrap();
        wait("the reload", &|e| matches!(e, Event::Loaded(Ok(_))));
        worker.send(Command::Render(job(edit as u64)));
        wait("the frame", &|e| matches!(e, Event::Frame(f) if f.job == edit as u64));
        latencies.push(started.elapsed());
    }
    latencies.sort();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!(
        "edit-to-pixels over {EDITS} edits (480x360, shadow lab, watcher debounce {} ms):",
        watcher::DEBOUNCE.as_millis()
    );
    println!(
        "  median {:.1} ms, p95 {:.1} ms, min {:.1} ms, max {:.1} ms",
        ms(latencies[EDITS / 2]),
        ms(latencies[EDITS * 95 / 100]),
        ms(latencies[0]),
        ms(latencies[EDITS - 1])
    );
    let _ = std::fs::remove_dir_all(&dir);
}
