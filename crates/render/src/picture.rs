//! Pictures read back from the GPU: a float image, a depth map. Below the renderer and its
//! frame, so that the readback (`target`) and everything that shows a picture can name them.

use std::path::Path;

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
