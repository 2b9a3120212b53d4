//! A soak of the workbench's save path: `SHADELAB_SAVES` saves (default 1000) of random valid
//! and broken edits to the shadow lab through the file watcher and the render worker, each
//! valid one rendered at 480x360 with its FLIP difference, as the workbench renders after a
//! good save. Prints the process's resident memory (RSS) after the first frame, after the
//! first tenth of the saves (lavapipe's and the driver's caches filled) and at the end, and
//! checks that every save got its answer: diagnostics for a broken one, a frame for a valid one.
//!
//! `cargo bench -p shadelab --bench soak`.

use shadelab::watcher;
use shadelab_effects::worker::{Event, Folders, Worker};
use shadelab_render::Shown;
use shadelab_render::{Lab, RenderRequest, Scene, workspace_root};
use shadelab_rng::Rng;
use shadelab_workbench::{Effect, Event as News, Frame};
use std::time::{Duration, Instant};

/// Resident memory of this process, from /proc (Linux), in MiB.
fn rss_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .unwrap_or(0.0);
    kib / 1024.0
}

fn main() {
    let saves: usize = std::env::var("SHADELAB_SAVES").ok().and_then(|n| n.parse().ok()).unwrap_or(1000);
    let root = workspace_root();
    let dir = std::env::temp_dir().join(format!("shadelab-soak-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("shadow")).unwrap();
    for name in ["light.wgsl", "shadow.wgsl"] {
        std::fs::copy(root.join("solutions/shadow").join(name), dir.join("shadow").join(name)).unwrap();
    }
    let scene_path = root.join("tasks/scenes/shadow.json");
    let scene = Scene::load(&scene_path).unwrap();
    let shadow = Lab::from_name("shadow").unwrap();
    let worker = Worker::spawn(Folders { root: root.clone(), shaders: dir.clone() }, || {});
    let sender = worker.sender();
    let compile = move || Effect::Compile { lab: shadow, scene: "scenes/shadow.json".into() };
    let _watcher = watcher::watch(&dir, move || sender.send(compile())).unwrap();
    let job = |id| {
        let request = RenderRequest::new(&scene, 480, 360, 2.0);
        Effect::Render(Frame { id, scene: "scenes/shadow.json".into(), request, shown: Shown::Both })
    };
    let next = |what: &str| match worker.events.recv_timeout(Duration::from_secs(60)) {
        Ok(e) => e,
        Err(_) => panic!("no answer to {what}"),
    };
    worker.send(compile());
    worker.send(job(0));
    while !matches!(next("the first frame"), Event::Difference(_)) {}
    let start = rss_mib();

    let file = dir.join("shadow/shadow.wgsl");
    let original = std::fs::read_to_string(&file).unwrap();
    let mut rng = Rng::new(1);
    let (mut valid, mut broken, mut after_tenth) = (0, 0, start);
    let started = Instant::now();
    for save in 1..=saves {
        let is_broken = rng.below(4) == 0;
        let text = if is_broken {
            // A syntax error somewhere in the file, at a random line.
            let lines: Vec<&str> = original.lines().collect();
            let at = rng.below(lines.len());
            let mut edited = lines.clone();
            let marker = format!("let broken_{save} = ;");
            edited.insert(at, &marker);
            edited.join("\n")
        } else {
            original.replacen(
                "return ambient + shadow_coeff",
                &format!("return ambient * {:.6} + shadow_coeff", 1.0 + save as f64 * 1e-6),
                1,
            )
        };
        std::fs::write(&file, text).unwrap();
        let loaded = loop {
            if let Event::Session(News::Compiled(result)) = next("a save") {
                break result;
            }
        };
        match loaded {
            Ok(_) => {
                valid += 1;
                worker.send(job(save as u64));
                while !matches!(next("a frame"), Event::Difference(d) if d.frame == save as u64) {}
            }
            Err(diagnostics) => {
                assert!(is_broken, "save {save}: a valid edit did not compile: {}", diagnostics[0]);
                broken += 1;
            }
        }
        if save == saves / 10 {
            after_tenth = rss_mib();
        }
        if save % (saves / 10).max(1) == 0 {
            println!("  after {save} saves: {:.0} MiB", rss_mib());
        }
    }
    let end = rss_mib();
    println!("{saves} saves ({valid} valid and rendered, {broken} broken) in {:.0} s", started.elapsed().as_secs_f64());
    println!(
        "RSS: {start:.0} MiB after the first frame, {after_tenth:.0} MiB after {} saves, {end:.0} MiB at the end: {:+.1}% over the run, {:+.1}% since the first tenth",
        saves / 10,
        (end / start - 1.0) * 100.0,
        (end / after_tenth - 1.0) * 100.0
    );
    let _ = std::fs::remove_dir_all(&dir);
}
