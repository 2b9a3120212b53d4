//! The measurement of a picture pair against exact visibility, in two halves: the pictures it
//! needs are drawn on the executor's device ([`Executor::shadow_pictures`]), and the rays are
//! cast on the CPU ([`ShadowPictures::measure`]), so that a driver can cast them on a thread of
//! their own while its device draws the next frame. The figures are the sweep's
//! (`shadelab_sweep::shadow`), for the same picture.

use crate::Executor;
use shadelab_render::assets::Assets;
use shadelab_render::{FloatImage, Msaa, RenderError, RenderRequest, Renderer, Scene, View};
use shadelab_sweep::shadow::{self, Pixel, Wrong};
use shadelab_workbench::{ACNE, MISSING, Measurement, ShadowError};
use std::hash::Hash;
use std::path::Path;

/// Frames timed per side: the median counts.
const TIMED: usize = 3;

/// What a measurement needs from the device: both sides' shadow terms of the picture, the
/// camera's depth, and each side's frame time.
pub struct ShadowPictures {
    scene: Scene,
    request: RenderRequest,
    depth: Vec<f32>,
    /// Yours, then the reference's.
    terms: [FloatImage; 2],
    millis: [f64; 2],
}

impl<K: Eq + Hash, A: Assets + Clone> Executor<K, A> {
    /// Draws what measuring `request`'s pair of `key` needs: its shadow term on both sides
    /// without multisampling (the reference's with its depth), and a few frames of the final
    /// image with the shadow map drawn anew each time, as the sweep times them.
    pub fn shadow_pictures(
        &mut self,
        key: K,
        scene: impl FnOnce() -> Result<Scene, String>,
        request: &RenderRequest,
    ) -> Result<ShadowPictures, String> {
        let [student, reference] = self.pairs().get(key, scene)?;
        let mut term = RenderRequest {
            view: View::ShadowTerm,
            msaa: Msaa::Off,
            crop: None,
            read_depth: true,
            read_shadow_map: false,
            ..request.clone()
        };
        let reference_frame = reference.render(&term).map_err(|e| e.to_string())?;
        let depth = reference_frame.depth.ok_or("the renderer read no depth back")?;
        term.read_depth = false;
        let student_frame = student.render(&term).map_err(|e| match e {
            RenderError::NoShaders => "your shaders have not compiled yet".to_owned(),
            e => e.to_string(),
        })?;
        let millis = [timed(student, &term)?, timed(reference, &term)?];
        Ok(ShadowPictures {
            scene: reference.scene().clone(),
            request: term,
            depth,
            terms: [student_frame.image, reference_frame.image],
            millis,
        })
    }
}

/// The median time of a few frames of the final image of `term`'s picture, each moving the
/// light by a hair so that its shadow map is drawn again, as an animated light's is.
fn timed(renderer: &mut Renderer, term: &RenderRequest) -> Result<f64, String> {
    let mut times = (1..=TIMED)
        .map(|k| {
            let request = RenderRequest { view: View::Final, time: term.time + k as f64 * 1e-4, ..term.clone() };
            let frame = renderer.render(&request).map_err(|e| e.to_string())?;
            Ok(frame.timings.frame().as_secs_f64() * 1e3)
        })
        .collect::<Result<Vec<f64>, String>>()?;
    times.sort_by(f64::total_cmp);
    Ok(times[TIMED / 2])
}

impl ShadowPictures {
    /// Casts a ray from every pixel to the light (the casters' meshes read from `assets`) and
    /// counts each side's wrong pixels; marks yours.
    pub fn measure(self, assets: &Path) -> Result<Measurement, String> {
        let [yours, reference] = &self.terms;
        let visibility = shadow::visibility(assets, &self.scene, &self.request, &self.depth, reference)?;
        let error = |term: &FloatImage| {
            let c = visibility.classify(term);
            ShadowError { pixels: c.pixels, acne: c.false_shadow, missing: c.missing_shadow, rmse: c.rmse() }
        };
        let mut marks = image::RgbaImage::new(self.request.width, self.request.height);
        for (mark, pixel) in marks.pixels_mut().zip(visibility.pixels(yours)) {
            match pixel {
                Pixel::Judged(Some(Wrong::FalseShadow), _) => mark.0 = ACNE,
                Pixel::Judged(Some(Wrong::MissingShadow), _) => mark.0 = MISSING,
                _ => {}
            }
        }
        Ok(Measurement {
            yours: error(yours),
            reference: error(reference),
            yours_ms: self.millis[0],
            reference_ms: self.millis[1],
            marks,
        })
    }
}
