//! Cube-map face size against error and run time, for the environment lab.
//!
//! Each size is a level of the lab's own map (`tasks/scenes/envmap.json`'s, 1024²), drawn as
//! the workbench's face-size parameter draws it, with trilinear filtering; the truth is the
//! picture at the scene's full map drawn at 4x the width and height and box-filtered down (16
//! samples per pixel, [`supersampled::truth`]). Error: RMSE of luminance over the whole
//! picture. The workbench measures a picture against the same truth, so its figures are these
//! for the same settings.

use crate::supersampled::{self, luminance_rmse};
use shadelab_render::scene::Sampling;
use shadelab_render::{Gpu, Msaa, Parameter, RenderRequest, Renderer, Scene};
use std::path::Path;

pub const FACE_SIZES: [u32; 5] = [64, 128, 256, 512, 1024];
/// The sweep's picture, width and height.
pub const PICTURE: (u32, u32) = (256, 192);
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

/// The sweep's request of the picture with faces of `size`.
pub fn request(scene: &Scene, size: u32) -> RenderRequest {
    let mut r = RenderRequest::new(scene, PICTURE.0, PICTURE.1, 0.0);
    r.msaa = Msaa::Off;
    r.sampling = Some(Sampling { mipmaps: true, anisotropy: 1 });
    r.tuning.set(Parameter::TextureSize, f64::from(size));
    r
}

/// One row per size of `sizes` (levels of the lab's map: [`FACE_SIZES`] lists them).
pub fn sweep(gpu: &Gpu, root: &Path, sizes: &[u32]) -> Result<Vec<Row>, String> {
    let scene = Scene::load(&root.join("tasks/scenes/envmap.json")).map_err(|e| e.to_string())?;
    let mut renderer = Renderer::new(gpu, scene.clone(), &root.join("assets")).map_err(|e| e.to_string())?;
    renderer.load_shaders(&root.join("solutions")).map_err(|d| d[0].to_string())?;
    let truth = supersampled::truth(&mut renderer, &request(&scene, FACE_SIZES[0]))?;

    let mut rows = Vec::new();
    for &face_size in sizes {
        let req = request(&scene, face_size);
        let image = renderer.render(&req).map_err(|e| e.to_string())?.image;
        let mut times: Vec<f64> = (0..TIMED)
            .map(|_| renderer.render(&req).map(|f| f.timings.frame().as_secs_f64() * 1e3).map_err(|e| e.to_string()))
            .collect::<Result<_, _>>()?;
        times.sort_by(f64::total_cmp);
        let texture_bytes =
            renderer.plan(&req).textures.iter().filter(|t| t.name == "cube map").map(|t| t.bytes()).sum();
        rows.push(Row { face_size, texture_bytes, rmse: luminance_rmse(&image, &truth), millis: times[TIMED / 2] });
    }
    Ok(rows)
}
