//! What a render produces: a float image (and optionally the light's depth map), with timings.

use std::path::Path;
use std::time::Duration;

/// A linear float RGBA image, row-major, top row first.
#[derive(Clone, Debug)]
pub struct FloatImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 4]>,
}

impl FloatImage {
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 4] {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Pixels with a NaN or infinite channel.
    pub fn non_finite_count(&self) -> usize {
        self.pixels.iter().filter(|p| p.iter().any(|c| !c.is_finite())).count()
    }

    /// 8-bit RGBA for PNG files and display. The shaders write display values directly, as the
    /// original WebGL lab did into its (non-sRGB) canvas, so no transfer curve is applied:
    /// the PNG shows what the lab showed. NaN becomes magenta so it cannot hide.
    pub fn to_rgba8(&self) -> image::RgbaImage {
        let bytes = self
            .pixels
            .iter()
            .flat_map(|p| if p.iter().any(|c| c.is_nan()) { [255, 0, 255, 255] } else { p.map(crate::encode::unorm8) })
            .collect();
        image::RgbaImage::from_raw(self.width, self.height, bytes).expect("four bytes per pixel")
    }

    pub fn save_png(&self, path: &Path) -> Result<(), image::ImageError> {
        self.to_rgba8().save(path)
    }
}

/// A depth texture read back: `size` x `size` values in [0, 1], top row first.
#[derive(Clone, Debug)]
pub struct DepthImage {
    pub size: u32,
    pub values: Vec<f32>,
}

impl DepthImage {
    pub fn at(&self, x: u32, y: u32) -> f32 {
        self.values[(y * self.size + x) as usize]
    }
}

#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// Encode, submit and wait for the GPU (not the readback).
    pub render: Duration,
    /// From the start of the first pass to the end of the last, by the GPU's timestamps, on
    /// adapters that have them.
    pub gpu: Option<Duration>,
    pub readback: Duration,
}

impl Timings {
    /// The GPU's time where the adapter measures it, the wall-clock render time otherwise.
    pub fn frame(&self) -> Duration {
        self.gpu.unwrap_or(self.render)
    }
}

#[derive(Clone, Debug)]
pub struct Frame {
    pub image: FloatImage,
    /// The light's depth map, when the request asked for it and the scene has one.
    pub shadow_map: Option<DepthImage>,
    /// The passes this frame ran: the plan's, less the shadow map's when the map was reused
    /// (same light, casters and shaders).
    pub passes: Vec<crate::plan::Pass>,
    /// The camera's depth buffer ([0, 1], row-major), when the request asked for it.
    pub depth: Option<Vec<f32>>,
    pub timings: Timings,
}
