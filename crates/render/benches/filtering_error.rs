//! Texture-filtering error against run time, for the filtering scene.
//!
//! `cargo bench -p shadelab-render --bench filtering_error [-- --csv FILE]`. The reference is
//! the scene rendered at 16x the width and height with level 0 only (linear filtering) and
//! box-filtered back down: 256 samples of the texture per pixel. Each mode renders at the
//! normal size; its error is the RMSE and the mean absolute difference of luminance against
//! the reference over the floor's pixels, next to its median render time (10 frames).

use shadelab_render::scene::Sampling;
use shadelab_render::{FloatImage, Gpu, Msaa, RenderRequest, Renderer, Scene, workspace_root};
use std::fmt::Write;
use std::time::Duration;

const SIZE: (u32, u32) = (256, 192);
const SUPERSAMPLE: u32 = 16;
const FRAMES: usize = 10;

fn luminance(p: [f32; 4]) -> f32 {
    (p[0] + p[1] + p[2]) / 3.0
}

fn main() {
    let csv_path = std::env::args().skip_while(|a| a != "--csv").nth(1);
    let root = workspace_root();
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    let scene = Scene::load(&root.join("tasks/scenes/filtering.json")).unwrap();
    let mut renderer = Renderer::new(&gpu, scene.clone(), &root.join("assets")).unwrap();
    renderer.load_shaders(&root.join("solutions")).unwrap();
    let request = |width, height, sampling| {
        let mut r = RenderRequest::new(&scene, width, height, 0.0);
        r.msaa = Msaa::Off;
        r.sampling = Some(sampling);
        r
    };

    let level0 = Sampling { mipmaps: false, anisotropy: 1 };
    let big = renderer.render(&request(SIZE.0 * SUPERSAMPLE, SIZE.1 * SUPERSAMPLE, level0)).unwrap().image;
    let reference: Vec<f32> = (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .map(|(x, y)| {
            let mut sum = 0.0;
            for dy in 0..SUPERSAMPLE {
                for dx in 0..SUPERSAMPLE {
                    sum += luminance(big.pixel(x * SUPERSAMPLE + dx, y * SUPERSAMPLE + dy));
                }
            }
            sum / (SUPERSAMPLE * SUPERSAMPLE) as f32
        })
        .collect();
    // Floor pixels: those the reference does not show as the clear colour.
    let clear = scene.clear_color[0] as f32;
    let floor: Vec<usize> = (0..reference.len()).filter(|&i| (reference[i] - clear).abs() > 1e-3).collect();

    println!("adapter: {}", gpu.summary());
    println!(
        "filtering scene {}x{}, reference {}x{} samples per pixel of level 0, {} floor pixels",
        SIZE.0,
        SIZE.1,
        SUPERSAMPLE,
        SUPERSAMPLE,
        floor.len()
    );
    println!("{:<22} {:>10} {:>12} {:>12}", "mode", "RMSE", "mean |err|", "median ms");
    let mut csv = String::from("mode,mipmaps,anisotropy,rmse,mean_abs_error,median_render_ms\n");
    let modes: Vec<(&str, Sampling)> = vec![
        ("no mipmaps (linear)", level0),
        ("trilinear", Sampling { mipmaps: true, anisotropy: 1 }),
        ("trilinear + aniso 2", Sampling { mipmaps: true, anisotropy: 2 }),
        ("trilinear + aniso 4", Sampling { mipmaps: true, anisotropy: 4 }),
        ("trilinear + aniso 8", Sampling { mipmaps: true, anisotropy: 8 }),
        ("trilinear + aniso 16", Sampling { mipmaps: true, anisotropy: 16 }),
    ];
    for (name, sampling) in modes {
        let req = request(SIZE.0, SIZE.1, sampling);
        let image: FloatImage = renderer.render(&req).unwrap().image;
        let mut times: Vec<Duration> = (0..FRAMES).map(|_| renderer.render(&req).unwrap().timings.render).collect();
        times.sort();
        let errors: Vec<f32> = floor.iter().map(|&i| luminance(image.pixels[i]) - reference[i]).collect();
        let rmse = (errors.iter().map(|e| e * e).sum::<f32>() / errors.len() as f32).sqrt();
        let mean = errors.iter().map(|e| e.abs()).sum::<f32>() / errors.len() as f32;
        let ms = times[FRAMES / 2].as_secs_f64() * 1e3;
        println!("{name:<22} {rmse:>10.4} {mean:>12.4} {ms:>12.2}");
        writeln!(csv, "{name},{},{},{rmse:.5},{mean:.5},{ms:.3}", sampling.mipmaps, sampling.anisotropy).unwrap();
    }
    if let Some(path) = csv_path {
        std::fs::write(&path, csv).unwrap();
        println!("wrote {path}");
    }
}
