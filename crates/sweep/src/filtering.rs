//! Texture-filtering error against run time, for the filtering scene (a checkerboard floor
//! seen at a grazing angle).
//!
//! The reference is the scene rendered at 16x the width and height from level 0 only (linear
//! filtering) and box-filtered back down: 256 samples of the texture per pixel. Each mode
//! renders at the normal size; its error is the RMSE of luminance against the reference over
//! the floor's pixels, next to its median render time.

use super::luminance;
use shadelab_render::scene::Sampling;
use shadelab_render::{Gpu, Msaa, RenderRequest, Renderer, Scene};
use std::path::Path;

const SIZE: (u32, u32) = (256, 192);
const SUPERSAMPLE: u32 = 16;
const TIMED: usize = 10;

pub const MODES: [(&str, Sampling); 6] = [
    ("no mipmaps (linear)", Sampling { mipmaps: false, anisotropy: 1 }),
    ("trilinear", Sampling { mipmaps: true, anisotropy: 1 }),
    ("trilinear + aniso 2", Sampling { mipmaps: true, anisotropy: 2 }),
    ("trilinear + aniso 4", Sampling { mipmaps: true, anisotropy: 4 }),
    ("trilinear + aniso 8", Sampling { mipmaps: true, anisotropy: 8 }),
    ("trilinear + aniso 16", Sampling { mipmaps: true, anisotropy: 16 }),
];

#[derive(Clone, Debug)]
pub struct Row {
    pub mode: &'static str,
    pub sampling: Sampling,
    pub rmse: f64,
    pub mean_abs_error: f64,
    pub millis: f64,
}

impl Row {
    pub const CSV_HEADER: &str = "mode,mipmaps,anisotropy,rmse,mean_abs_error,median_render_ms";

    pub fn csv(&self) -> String {
        format!(
            "{},{},{},{:.5},{:.5},{:.3}",
            self.mode, self.sampling.mipmaps, self.sampling.anisotropy, self.rmse, self.mean_abs_error, self.millis
        )
    }
}

pub fn sweep(gpu: &Gpu, root: &Path) -> Result<Vec<Row>, String> {
    let scene = Scene::load(&root.join("tasks/scenes/filtering.json")).map_err(|e| e.to_string())?;
    let mut renderer = Renderer::new(gpu, scene.clone(), &root.join("assets")).map_err(|e| e.to_string())?;
    renderer.load_shaders(&root.join("solutions")).map_err(|d| d[0].to_string())?;
    let request = |width, height, sampling| {
        let mut r = RenderRequest::new(&scene, width, height, 0.0);
        r.msaa = Msaa::Off;
        r.sampling = Some(sampling);
        r
    };
    let mut render = |r: &RenderRequest| renderer.render(r).map_err(|e| e.to_string());

    let big = render(&request(SIZE.0 * SUPERSAMPLE, SIZE.1 * SUPERSAMPLE, MODES[0].1))?.image;
    let reference = super::box_filtered_luminance(&big, SUPERSAMPLE);
    // The floor: what the reference does not show as the clear colour.
    let clear = scene.clear_color[0];
    let floor: Vec<usize> = (0..reference.len()).filter(|&i| (reference[i] - clear).abs() > 1e-3).collect();

    let mut rows = Vec::new();
    for (mode, sampling) in MODES {
        let req = request(SIZE.0, SIZE.1, sampling);
        let image = render(&req)?.image;
        let mut times: Vec<f64> = (0..TIMED)
            .map(|_| render(&req).map(|f| f.timings.frame().as_secs_f64() * 1e3))
            .collect::<Result<_, _>>()?;
        times.sort_by(f64::total_cmp);
        let errors: Vec<f64> = floor.iter().map(|&i| luminance(image.pixels[i]) - reference[i]).collect();
        let n = errors.len().max(1) as f64;
        rows.push(Row {
            mode,
            sampling,
            rmse: (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            mean_abs_error: errors.iter().map(|e| e.abs()).sum::<f64>() / n,
            millis: times[TIMED / 2],
        });
    }
    Ok(rows)
}
