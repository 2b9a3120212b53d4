//! The measurement of a picture pair against its lab's truth ([`Truth`]), in two halves: the
//! pictures it needs are drawn on the executor's device ([`Executor::to_measure`]), and the
//! rest is computed on the CPU ([`ToMeasure::measure`]: the rays cast, the errors summed), so
//! that a driver can do that on a thread of its own while its device draws the next frame. The
//! figures are the sweeps' (`shadelab_sweep::shadow`, `shadelab_sweep::cubemap`), for the same
//! picture.

use crate::Executor;
use crate::judge::{self, measured, yours_failed};
use shadelab_render::assets::Assets;
use shadelab_render::{FloatImage, RenderRequest, Renderer, Scene, View};
use shadelab_sweep::shadow;
use shadelab_sweep::supersampled;
use shadelab_workbench::{Measurement, Truth};
use std::hash::Hash;
use std::path::Path;

/// Frames timed per side: the median counts.
const TIMED: usize = 3;

/// What a measurement needs from the device: what each side drew of the picture (without
/// multisampling), what it is judged against, and each side's frame time.
pub struct ToMeasure {
    scene: Scene,
    request: RenderRequest,
    /// Yours, then the reference's: shadow terms against visibility, final images against
    /// the supersampled picture.
    pictures: [FloatImage; 2],
    against: Against,
    millis: [f64; 2],
}

enum Against {
    /// The camera's depth of each pixel, for the rays to the light.
    Visibility { depth: Vec<f32> },
    /// The luminance of the picture supersampled ([`supersampled::truth`]).
    Supersampled { truth: Vec<f64> },
}

impl<K: Eq + Hash, A: Assets + Clone> Executor<K, A> {
    /// Draws what measuring `request`'s pair of `key` needs, without multisampling: against
    /// visibility the shadow term of both sides (the reference's with its depth), against the
    /// supersampled picture both final images and the reference's at 16 samples a pixel; and
    /// a few frames of the final image with the shadow map drawn anew each time, as the sweep
    /// times them.
    pub fn to_measure(
        &mut self,
        key: K,
        scene: impl FnOnce() -> Result<Scene, String>,
        request: &RenderRequest,
    ) -> Result<ToMeasure, String> {
        let [student, reference] = self.pairs().get(key, scene)?;
        let lab = reference.scene().lab;
        let truth = Truth::of(lab).ok_or_else(|| format!("the {lab} lab has nothing to measure against"))?;
        let mut term = measured(request, truth);
        let reference_frame = reference.render(&term).map_err(|e| e.to_string())?;
        let against = match truth {
            Truth::Visibility => {
                Against::Visibility { depth: reference_frame.depth.ok_or("the renderer read no depth back")? }
            }
            Truth::Supersampled => Against::Supersampled { truth: supersampled::truth(reference, &term)? },
        };
        term.read_depth = false;
        let student_frame = student.render(&term).map_err(yours_failed)?;
        let millis = [timed(student, &term)?, timed(reference, &term)?];
        Ok(ToMeasure {
            scene: reference.scene().clone(),
            request: term,
            pictures: [student_frame.image, reference_frame.image],
            against,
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

impl ToMeasure {
    /// Judges each side against the truth and marks where yours is wrong: against
    /// visibility, a ray cast from every pixel to the light (the casters' meshes read from
    /// `assets`), each side's wrong pixels counted; against the supersampled picture, the
    /// luminance RMSE.
    pub fn measure(self, assets: &Path) -> Result<Measurement, String> {
        let [yours, reference] = &self.pictures;
        let frame_ms = Some(self.millis);
        Ok(match &self.against {
            Against::Visibility { depth } => {
                let visibility = shadow::visibility(assets, &self.scene, &self.request, depth, reference)?;
                judge::against_visibility(&visibility, [yours, reference], frame_ms)
            }
            Against::Supersampled { truth } => judge::against_supersampled([yours, reference], truth, frame_ms),
        })
    }
}
