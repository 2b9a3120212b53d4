//! How long FLIP of two renders takes: the whole pictures as FLIP's own function measures
//! them, against [`flip_pictures_in_bands`] (only the part that differs, in one band and in a
//! band per core), for pairs of the shadow lab that differ in more or fewer places; and the
//! colour difference the workbench's difference view shows while the camera moves
//! ([`colour_difference_heat_map`]).
//!
//! `cargo bench -p shadelab-grade --bench flip_time`.

use shadelab_grade::metric::{colour_difference_heat_map, flip_pictures_in_bands};
use shadelab_render::{Gpu, RenderRequest, Renderer, Scene, workspace_root};
use std::time::{Duration, Instant};

const RUNS: usize = 9;

/// The median time of `f` over `RUNS` runs, in milliseconds.
fn median_ms(mut f: impl FnMut()) -> f64 {
    let mut times: Vec<Duration> = (0..RUNS)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    times.sort();
    times[RUNS / 2].as_secs_f64() * 1e3
}

fn main() {
    let root = workspace_root();
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    println!("adapter: {}", gpu.summary());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let scene = Scene::load(&root.join("tasks/scenes/shadow.json")).unwrap();
    let renderer = |shaders: &str| {
        let mut renderer = Renderer::new(&gpu, scene.clone(), &root.join("assets")).unwrap();
        renderer.load_shaders(&root.join(shaders)).unwrap();
        renderer
    };
    let (mut reference, mut handout) = (renderer("solutions"), renderer("shaders"));
    println!("shadow lab, t = 2 s, median of {RUNS}; {cores} cores");
    println!(
        "{:>9} {:<38} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "size", "against the reference", "differing", "their box", "whole ms", "part ms", "bands ms", "colour ms"
    );
    for [width, height] in [[480, 360], [800, 600]] {
        let request = RenderRequest::new(&scene, width, height, 2.0);
        let picture = |r: &mut Renderer, time: f64, pcf: bool| {
            r.render(&RenderRequest { time, pcf: Some(pcf), ..request.clone() }).unwrap().image.to_rgba8()
        };
        let truth = picture(&mut reference, 2.0, true);
        let pairs = [
            ("0.1 s later (light and figure moved)", picture(&mut reference, 2.1, true)),
            ("the handout (no shadows)", picture(&mut handout, 2.0, true)),
            ("PCF off (shadow edges)", picture(&mut reference, 2.0, false)),
        ];
        for (name, test) in &pairs {
            let rgb = |p: &image::RgbaImage| {
                let bytes = p.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
                flip_rs::RgbImage::new(width as usize, height as usize, bytes).unwrap()
            };
            let (a, b) = (rgb(&truth), rgb(test));
            let whole = median_ms(|| drop(flip_rs::ldr_flip(&a, &b, flip_rs::DEFAULT_PPD).unwrap()));
            let part = median_ms(|| drop(flip_pictures_in_bands(&truth, test, 1)));
            let bands = median_ms(|| drop(flip_pictures_in_bands(&truth, test, cores)));
            let colour = median_ms(|| drop(colour_difference_heat_map(&truth, test)));
            let differing: Vec<(u32, u32)> = truth
                .enumerate_pixels()
                .filter(|&(x, y, r)| r.0[..3] != test.get_pixel(x, y).0[..3])
                .map(|(x, y, _)| (x, y))
                .collect();
            let share = differing.len() as f64 / f64::from(width * height);
            let span = |v: &dyn Fn(&(u32, u32)) -> u32| {
                differing.iter().map(v).max().map_or(0, |hi| hi + 1 - differing.iter().map(v).min().unwrap())
            };
            let boxed = f64::from(span(&|p| p.0) * span(&|p| p.1)) / f64::from(width * height);
            println!(
                "{:>9} {name:<38} {:>8.1}% {:>8.1}% {whole:>9.1} {part:>9.1} {bands:>9.1} {colour:>9.2}",
                format!("{width}x{height}"),
                share * 100.0,
                boxed * 100.0
            );
        }
    }
}
