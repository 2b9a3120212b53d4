//! A measurement without waiting, for a driver whose one thread also draws the frames (the
//! page): the pictures read back as the GPU finishes them, and against visibility the rays
//! cast a share at a time, one share a poll, so no frame waits for all of them. The frames are
//! not timed: a browser says that work is done only after a delay of its own, so
//! [`Measurement::frame_ms`] is `None`.

use crate::judge;
use shadelab_render::assets::Assets;
use shadelab_render::target::{PendingDepth, PendingImage};
use shadelab_render::{FloatImage, Gpu, RenderRequest, Scene};
use shadelab_sweep::shadow::Casting;
use shadelab_sweep::supersampled;
use shadelab_workbench::Measurement;

/// The rays cast at each poll: about a tenth of a 480x360 picture's, a few milliseconds of a
/// frame in a browser.
const RAYS_A_POLL: usize = 16_384;

/// A measurement on its way.
pub struct PendingMeasure(Stage);

enum Stage {
    /// Yours, the reference's and the truth's pictures on their way back.
    Supersampled([PendingImage; 3]),
    /// Both shadow terms (yours, the reference's) and the camera's depth on their way back, and
    /// the picture's scene and request, which the rays need.
    Reading { terms: [PendingImage; 2], depth: PendingDepth, scene: Box<Scene>, request: Box<RenderRequest> },
    /// The rays being cast.
    Casting { casting: Box<Casting>, terms: Box<[FloatImage; 2]> },
}

/// What a step of a measurement came to.
pub(crate) enum Step {
    Waiting(PendingMeasure),
    Done(Result<Measurement, String>),
}

impl PendingMeasure {
    /// Against the supersampled picture: yours, the reference's and the truth's pictures.
    pub(crate) fn supersampled(pictures: [PendingImage; 3]) -> Self {
        Self(Stage::Supersampled(pictures))
    }

    /// Against exact visibility: both shadow terms and the camera's depth of `request`'s
    /// picture of `scene`.
    pub(crate) fn visibility(
        terms: [PendingImage; 2],
        depth: PendingDepth,
        scene: Scene,
        request: RenderRequest,
    ) -> Self {
        Self(Stage::Reading { terms, depth, scene: Box::new(scene), request: Box::new(request) })
    }

    /// Takes the next step that is ready (a share of the rays, the casters' meshes read from
    /// `assets`).
    pub(crate) fn step(self, gpu: &Gpu, assets: &(impl Assets + ?Sized)) -> Step {
        let taken = |p: PendingImage| p.take().map_err(|e| e.to_string());
        match self.0 {
            Stage::Supersampled(pictures) if pictures.iter().all(|p| p.is_ready(gpu)) => Step::Done((|| {
                let [yours, reference, big] = pictures.map(taken);
                Ok(judge::against_supersampled([&yours?, &reference?], &supersampled::truth_of(&big?), None))
            })()),
            Stage::Reading { terms, depth, scene, request }
                if terms.iter().all(|p| p.is_ready(gpu)) && depth.is_ready(gpu) =>
            {
                let started = (|| {
                    let [yours, reference] = terms.map(taken);
                    let (yours, reference) = (yours?, reference?);
                    let depth = depth.take().map_err(|e| e.to_string())?;
                    let casting = Casting::new(assets, &scene, &request, depth, &reference)?;
                    Ok(Stage::Casting { casting: Box::new(casting), terms: Box::new([yours, reference]) })
                })();
                match started {
                    Ok(stage) => Step::Waiting(Self(stage)),
                    Err(e) => Step::Done(Err(e)),
                }
            }
            Stage::Casting { mut casting, terms } => {
                if !casting.cast(RAYS_A_POLL) {
                    return Step::Waiting(Self(Stage::Casting { casting, terms }));
                }
                let [yours, reference] = &*terms;
                Step::Done(Ok(judge::against_visibility(&casting.finish(), [yours, reference], None)))
            }
            stage => Step::Waiting(Self(stage)),
        }
    }
}
