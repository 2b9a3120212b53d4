//! How a pair's student picture differs from the reference's, as the difference view shows
//! it: FLIP once the pair is done, each pixel's largest channel difference while the camera
//! moves. Both drivers make it here; they differ only in where the pictures come from (read
//! back in the page, already on the CPU natively).

use shadelab_render::Gpu;
use shadelab_render::target::PendingImage;
use shadelab_render::wgpu;
use shadelab_workbench::{Event, Heat};

/// A pair's heat map and what it measures.
pub struct Difference {
    /// The frame it is of, as its driver counts them.
    pub frame: u64,
    pub heat_map: image::RgbaImage,
    pub heat: Heat,
}

impl Difference {
    /// FLIP of the pair, the differing rows cut into `bands` measured at once (see
    /// `metric::flip_pictures_in_bands`; 1 where there are no threads).
    pub fn flip(frame: u64, reference: &image::RgbaImage, student: &image::RgbaImage, bands: usize) -> Self {
        let d = shadelab_grade::metric::flip_pictures_in_bands(reference, student, bands);
        let heat = Heat::Flip(d.mean());
        Self { frame, heat_map: image::DynamicImage::ImageRgb8(d.heat_map).to_rgba8(), heat }
    }

    /// The largest channel difference per pixel: a millisecond where FLIP takes about as long
    /// as a frame, so a moving difference view follows the camera.
    pub fn colour(frame: u64, reference: &image::RgbaImage, student: &image::RgbaImage) -> Self {
        let heat_map = shadelab_grade::metric::colour_difference_heat_map(reference, student);
        Self { frame, heat_map, heat: Heat::Colour }
    }

    /// The session's news of it under the session's `frame`: FLIP's mean (the colour
    /// difference has none).
    pub fn event(&self, frame: u64) -> Option<Event> {
        match self.heat {
            Heat::Flip(flip_mean) => Some(Event::Difference { frame, flip_mean }),
            Heat::Colour => None,
        }
    }
}

/// A pair's pictures on their way back from the GPU, for their FLIP difference: where the
/// pictures stay on the GPU for the screen (the page's).
pub struct PendingDifference {
    pictures: [PendingImage; 2],
    frame: u64,
}

impl PendingDifference {
    /// Starts reading back the `student`'s and the `reference`'s picture of `frame`.
    pub fn new(gpu: &Gpu, student: &wgpu::Texture, reference: &wgpu::Texture, frame: u64) -> Self {
        Self { pictures: [student, reference].map(|t| PendingImage::new(gpu, t)), frame }
    }

    pub fn frame(&self) -> u64 {
        self.frame
    }

    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        self.pictures.iter().all(|p| p.is_ready(gpu))
    }

    /// The FLIP difference, once [`Self::is_ready`].
    pub fn take(self) -> Result<Difference, String> {
        let [student, reference] = self.pictures.map(PendingImage::take);
        let (student, reference) = (student.map_err(|e| e.to_string())?, reference.map_err(|e| e.to_string())?);
        Ok(Difference::flip(self.frame, &reference.to_rgba8(), &student.to_rgba8(), 1))
    }
}
