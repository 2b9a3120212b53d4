//! Cube-map face size against error and run time, for the environment lab.
//!
//! The star field is a function of direction (`shadelab_assets::starfield`), so it can be made
//! at any face size. Each size is rendered with trilinear filtering; the reference is the
//! largest size rendered at 4x the width and height and box-filtered down (16 samples per
//! pixel). Error: RMSE of luminance over the whole picture.

use super::luminance;
use shadelab_render::scene::Sampling;
use shadelab_render::{Gpu, Msaa, RenderRequest, Renderer, Scene};
use std::path::{Path, PathBuf};

pub const FACE_SIZES: [u32; 6] = [64, 128, 256, 512, 1024, 2048];
const SIZE: (u32, u32) = (256, 192);
const SUPERSAMPLE: u32 = 4;
const TIMED: usize = 7;

#[derive(Clone, Debug)]
pub struct Row {
    pub face_size: u32,
    pub texture_bytes: u64,
    pub rmse: f64,
    pub millis: f64,
}

impl Row {
    pub const CSV_HEADER: &str = "face_size,texture_bytes,rmse,median_render_ms";

    pub fn csv(&self) -> String {
        format!("{},{},{:.5},{:.3}", self.face_size, self.texture_bytes, self.rmse, self.millis)
    }
}

/// An assets folder whose star field has faces of `size`, sharing the real meshes.
fn assets_with_faces(root: &Path, size: u32) -> Result<PathBuf, String> {
    let dir = std::env::temp_dir().join(format!("shadelab-sweep-cube-{}-{size}", std::process::id()));
    let faces = dir.join("textures/starfield");
    std::fs::create_dir_all(&faces).map_err(|e| e.to_string())?;
    let meshes = dir.join("meshes");
    if !meshes.exists() {
        std::os::unix::fs::symlink(root.join("assets/meshes"), &meshes).map_err(|e| e.to_string())?;
    }
    for (image, name) in shadelab_assets::starfield::faces(size).iter().zip(shadelab_render::scene::CUBE_FACES) {
        image.save(faces.join(format!("{name}.png"))).map_err(|e| e.to_string())?;
    }
    Ok(dir)
}

pub fn sweep(gpu: &Gpu, root: &Path) -> Result<Vec<Row>, String> {
    let scene = Scene::load(&root.join("tasks/scenes/envmap.json")).map_err(|e| e.to_string())?;
    let request = |width, height| {
        let mut r = RenderRequest::new(&scene, width, height, 0.0);
        r.msaa = Msaa::Off;
        r.sampling = Some(Sampling { mipmaps: true, anisotropy: 1 });
        r
    };
    let mut renderers = Vec::new();
    for size in FACE_SIZES {
        let assets = assets_with_faces(root, size)?;
        let mut r = Renderer::new(gpu, scene.clone(), &assets).map_err(|e| e.to_string())?;
        r.load_shaders(&root.join("solutions")).map_err(|d| d[0].to_string())?;
        let _ = std::fs::remove_dir_all(&assets);
        renderers.push((size, r));
    }
    let largest = &mut renderers.last_mut().expect("sizes are listed").1;
    let big = largest.render(&request(SIZE.0 * SUPERSAMPLE, SIZE.1 * SUPERSAMPLE)).map_err(|e| e.to_string())?.image;
    let reference = super::box_filtered_luminance(&big, SUPERSAMPLE);

    let mut rows = Vec::new();
    for (face_size, r) in &mut renderers {
        let req = request(SIZE.0, SIZE.1);
        let image = r.render(&req).map_err(|e| e.to_string())?.image;
        let mut times: Vec<f64> = (0..TIMED)
            .map(|_| r.render(&req).map(|f| f.timings.frame().as_secs_f64() * 1e3).map_err(|e| e.to_string()))
            .collect::<Result<_, _>>()?;
        times.sort_by(f64::total_cmp);
        let squared: f64 = image.pixels.iter().zip(&reference).map(|(p, r)| (luminance(*p) - r).powi(2)).sum();
        let texture_bytes = r.plan(&req).textures.iter().filter(|t| t.name == "cube map").map(|t| t.bytes()).sum();
        rows.push(Row {
            face_size: *face_size,
            texture_bytes,
            rmse: (squared / reference.len() as f64).sqrt(),
            millis: times[TIMED / 2],
        });
    }
    Ok(rows)
}
