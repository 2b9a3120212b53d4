//! Frame time of every lab and shader reload time, printed as tables.
//!
//! `cargo bench -p shadelab-render --bench frame_time`. Frame time is render + readback of
//! one frame at t = 2 s with the reference shaders (median and 95th percentile of 20 frames
//! after 3 warm-up frames). Reload time is what a save costs the workbench: read the files,
//! parse + validate with naga, create shader modules and pipelines. Last, an edit through the
//! workbench's [`Pairs`] with one and with every shadow scene opened: the edit's compile, and
//! the compile with the student's picture drawn, which should not grow with the scenes opened
//! (only the scene shown is compiled at an edit).

use shadelab_render::Lab;
use shadelab_render::shader::{ShaderSet, SourceFile};
use shadelab_render::{ColourTarget, Gpu, Msaa, Pairs, RenderRequest, Renderer, Scene, workspace_root};
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

const FRAMES: usize = 20;
const WARMUP: usize = 3;

fn percentile(samples: &mut [Duration], p: f64) -> Duration {
    samples.sort();
    samples[((samples.len() - 1) as f64 * p).round() as usize]
}

fn ms(d: Duration) -> String {
    format!("{:.1}", d.as_secs_f64() * 1e3)
}

/// `request` rendered after the warm-up frames: the whole frame's median and p95, and the
/// median of the render alone, as table columns.
fn measure(renderer: &mut Renderer, request: &RenderRequest) -> String {
    let (mut total, mut render) = (Vec::new(), Vec::new());
    for i in 0..WARMUP + FRAMES {
        let t = Instant::now();
        let frame = renderer.render(request).unwrap();
        if i >= WARMUP {
            total.push(t.elapsed());
            render.push(frame.timings.render);
        }
    }
    format!(
        "{:>12} {:>10} {:>14}",
        ms(percentile(&mut total, 0.5)),
        ms(percentile(&mut total, 0.95)),
        ms(percentile(&mut render, 0.5))
    )
}

fn main() {
    let root = workspace_root();
    let started = Instant::now();
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    println!("adapter: {}", gpu.summary());
    println!("adapter + device: {} ms", ms(started.elapsed()));

    let scene = Scene::load(&root.join("tasks/scenes/shadow.json")).unwrap();
    let mut renderer = Renderer::new(&gpu, scene.clone(), &root.join("assets")).unwrap();
    renderer.load_shaders(&root.join("solutions")).unwrap();

    println!("\nshadow lab, reference shaders, shadow map {0}x{0}, t = 2 s", scene.shadow().unwrap().map_size);
    println!("{:>10} {:>5} {:>5} {:>12} {:>10} {:>14}", "size", "msaa", "pcf", "median ms", "p95 ms", "render-only ms");
    for size in [512, 1024] {
        for msaa in [Msaa::Off, Msaa::X4] {
            for pcf in [false, true] {
                let mut request = RenderRequest::new(&scene, size, size, 2.0);
                request.msaa = msaa;
                request.pcf = Some(pcf);
                let pcf = if pcf { "3x3" } else { "off" };
                println!(
                    "{:>10} {:>5} {pcf:>5} {}",
                    format!("{size}x{size}"),
                    msaa.samples(),
                    measure(&mut renderer, &request)
                );
            }
        }
    }

    for name in ["envmap", "filtering", "normalmap"] {
        let scene = Scene::load(&root.join("tasks/scenes").join(format!("{name}.json"))).unwrap();
        let mut renderer = Renderer::new(&gpu, scene.clone(), &root.join("assets")).unwrap();
        renderer.load_shaders(&root.join("solutions")).unwrap();
        println!("\n{name} lab, reference shaders, the scene's filtering, t = 2 s");
        println!("{:>10} {:>5} {:>12} {:>10} {:>14}", "size", "msaa", "median ms", "p95 ms", "render-only ms");
        for size in [512, 1024] {
            for msaa in [Msaa::Off, Msaa::X4] {
                let mut request = RenderRequest::new(&scene, size, size, 2.0);
                request.msaa = msaa;
                println!("{:>10} {:>5} {}", format!("{size}x{size}"), msaa.samples(), measure(&mut renderer, &request));
            }
        }
    }

    println!("\npixel inspector: one click, both sides (student and reference renderers), 480x360, t = 2 s");
    println!("{:>10} {:>12} {:>10} {:>12}", "lab", "median ms", "p95 ms", "first ms");
    for name in ["shadow", "envmap", "normalmap"] {
        let scene = Scene::load(&root.join("tasks/scenes").join(format!("{name}.json"))).unwrap();
        let mut sides = [(); 2].map(|_| {
            let mut r = Renderer::new(&gpu, scene.clone(), &root.join("assets")).unwrap();
            r.load_shaders(&root.join("solutions")).unwrap();
            r
        });
        let request = RenderRequest::new(&scene, 480, 360, 2.0);
        let mut times = Vec::new();
        for i in 0..=FRAMES {
            let pixel = [(i as u32 * 37) % 480, 120 + (i as u32 * 11) % 200];
            let t = Instant::now();
            for side in &mut sides {
                side.inspect(&request, pixel).unwrap();
            }
            times.push(t.elapsed());
        }
        let first = times.remove(0);
        println!(
            "{name:>10} {:>12} {:>10} {:>12}",
            ms(percentile(&mut times, 0.5)),
            ms(percentile(&mut times, 0.95)),
            ms(first)
        );
    }

    println!("\nshader reload ({FRAMES} reloads of solutions/shadow; the first pays the JIT cache)");
    let (mut read, mut check, mut create, mut whole) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..FRAMES {
        let t0 = Instant::now();
        let set = shadow_lab().load(&root.join("solutions")).unwrap();
        let t1 = Instant::now();
        let checked = Lab::from_name(&set.lab).unwrap().check(&set).unwrap();
        let t2 = Instant::now();
        renderer.set_checked_shaders(checked).unwrap();
        let t3 = Instant::now();
        read.push(t1 - t0);
        check.push(t2 - t1);
        create.push(t3 - t2);
        whole.push(t3 - t0);
    }
    let first = whole[0];
    println!("  read files         median {} ms", ms(percentile(&mut read, 0.5)));
    println!("  parse + validate   median {} ms", ms(percentile(&mut check, 0.5)));
    println!("  modules+pipelines  median {} ms", ms(percentile(&mut create, 0.5)));
    println!(
        "  total              median {} ms, p95 {} ms, first {} ms",
        ms(percentile(&mut whole, 0.5)),
        ms(percentile(&mut whole, 0.95)),
        ms(first)
    );

    println!("\nan edit in the workbench's pairs ({FRAMES} edits of solutions/shadow's text, 512x512, t = 2 s)");
    println!("{:>14} {:>18} {:>26}", "scenes opened", "compile median ms", "compile + picture median ms");
    let scenes = ["shadow.json", "shadow-glowing-floor.json", "shadow-map-512.json", "shadow-off-centre.json"];
    for opened in [1, scenes.len()] {
        let (compile, whole) = edits(&gpu, &root, &scenes[..opened]);
        println!("{opened:>14} {compile:>18} {whole:>26}");
    }
}

/// Edits of the reference's text compiled into the first of `scenes` (the one shown) and its
/// student picture drawn, with every scene's pair made and drawn first: the medians of the
/// compile and of the compile with the picture.
fn edits(gpu: &Gpu, root: &Path, scenes: &[&str]) -> (String, String) {
    let reference = shadow_lab().load(&root.join("solutions")).unwrap();
    let mut pairs = Pairs::new(gpu, root.join("assets"), vec![reference.clone()], ColourTarget::Display);
    let scene_of = |name: &str| {
        let path = root.join("tasks/scenes").join(name);
        (path.clone(), move || Scene::load(&path).map_err(|e| e.to_string()))
    };
    let (shown, scene) = scene_of(scenes[0]);
    pairs.compile(reference.clone(), shown.clone(), &scene).unwrap().unwrap();
    for &name in scenes {
        let (key, scene) = scene_of(name);
        let request = RenderRequest::new(&scene().unwrap(), 64, 64, 2.0);
        pairs.get(key, &scene).unwrap()[0].render(&request).unwrap();
    }
    let request = RenderRequest::new(&scene().unwrap(), 512, 512, 2.0);
    let (mut compile, mut whole) = (Vec::new(), Vec::new());
    for edit in 0..FRAMES {
        // A text never compiled before, as a student's edit is.
        let files = reference
            .files()
            .iter()
            .map(|f| Arc::new(SourceFile { text: format!("{}\n// {edit}\n", f.text), ..(**f).clone() }));
        let code = ShaderSet::from_files(&reference.root, &reference.lab, files.collect());
        let t = Instant::now();
        pairs.compile(code, shown.clone(), &scene).unwrap().unwrap();
        compile.push(t.elapsed());
        pairs.get(shown.clone(), &scene).unwrap()[0].render(&request).unwrap();
        whole.push(t.elapsed());
    }
    (ms(percentile(&mut compile, 0.5)), ms(percentile(&mut whole, 0.5)))
}

/// The shadow lab, which these tests exercise.
fn shadow_lab() -> Lab {
    Lab::from_name("shadow").expect("the shadow lab is registered")
}
