//! A measurement without waiting, for a driver whose one thread also draws the frames (the
//! page): the pictures read back as the GPU finishes them, and against visibility the rays
//! cast a share at a time, one share a poll, so no frame waits for all of them. Each side's
//! frame is timed by the GPU's timestamps, read back too, where the device has them (a
//! browser's word that work is done comes after a delay of its own, so there is no other
//! clock); elsewhere [`Measurement::frame_ms`] is `None`.

use crate::judge;
use shadelab_render::assets::Assets;
use shadelab_render::target::{PendingDepth, PendingImage};
use shadelab_render::{FloatImage, Gpu, PendingTime, RenderRequest, Scene};
use shadelab_sweep::shadow::Casting;
use shadelab_sweep::supersampled;
use shadelab_workbench::Measurement;

/// The rays cast at each poll: about a tenth of a 480x360 picture's, a few milliseconds of a
/// frame in a browser.
const RAYS_A_POLL: usize = 16_384;

/// A measurement on its way, and each side's frame time (yours, the reference's) where the
/// device has timestamps.
pub struct PendingMeasure {
    stage: Stage,
    times: Option<[PendingTime; 2]>,
}

enum Stage {
    /// Yours, the reference's and the truth's pictures on their way back.
    Supersampled([PendingImage; 3]),
    /// Both shadow terms (yours, the reference's) and the camera's depth on their way back, and
    /// the picture's scene and request, which the rays need.
    Reading { terms: [PendingImage; 2], depth: PendingDepth, scene: Box<Scene>, request: Box<RenderRequest> },
    /// The rays being cast.
    Casting { casting: Box<Casting>, terms: Box<[FloatImage; 2]> },
    /// Judged, the frames' times still on their way.
    Judged(Box<Measurement>),
}

/// What a step of a measurement came to.
pub(crate) enum Step {
    Waiting(Box<PendingMeasure>),
    Done(Result<Measurement, String>),
}

impl PendingMeasure {
    /// Against the supersampled picture: yours, the reference's and the truth's pictures.
    pub(crate) fn supersampled(pictures: [PendingImage; 3]) -> Self {
        Self { stage: Stage::Supersampled(pictures), times: None }
    }

    /// Against exact visibility: both shadow terms and the camera's depth of `request`'s
    /// picture of `scene`.
    pub(crate) fn visibility(
        terms: [PendingImage; 2],
        depth: PendingDepth,
        scene: Scene,
        request: RenderRequest,
    ) -> Self {
        Self { stage: Stage::Reading { terms, depth, scene: Box::new(scene), request: Box::new(request) }, times: None }
    }

    /// With each side's frame time on its way (yours, the reference's).
    pub(crate) fn timed(self, times: Option<[PendingTime; 2]>) -> Self {
        Self { times, ..self }
    }

    /// Takes the next step that is ready (a share of the rays, the casters' meshes read from
    /// `assets`).
    pub(crate) fn step(self, gpu: &Gpu, assets: &(impl Assets + ?Sized)) -> Step {
        let Self { stage, times } = self;
        let judged = match stage.step(gpu, assets) {
            Ok(Stage::Judged(measurement)) => measurement,
            Ok(stage) => return Step::Waiting(Box::new(Self { stage, times })),
            Err(e) => return Step::Done(Err(e)),
        };
        match times {
            Some(times) if !times.iter().all(|t| t.is_ready(gpu)) => {
                Step::Waiting(Box::new(Self { stage: Stage::Judged(judged), times: Some(times) }))
            }
            times => {
                let millis = |t: PendingTime| t.take().map(|d| d.as_secs_f64() * 1e3);
                let frame_ms = times.and_then(|[yours, theirs]| Some([millis(yours)?, millis(theirs)?]));
                Step::Done(Ok(Measurement { frame_ms, ..*judged }))
            }
        }
    }
}

impl Stage {
    /// The next stage, once this one's readbacks have come (itself until then).
    fn step(self, gpu: &Gpu, assets: &(impl Assets + ?Sized)) -> Result<Stage, String> {
        let taken = |p: PendingImage| p.take().map_err(|e| e.to_string());
        match self {
            Stage::Supersampled(pictures) if pictures.iter().all(|p| p.is_ready(gpu)) => {
                let [yours, reference, big] = pictures.map(taken);
                let truth = supersampled::truth_of(&big?);
                Ok(Stage::Judged(Box::new(judge::against_supersampled([&yours?, &reference?], &truth, None))))
            }
            Stage::Reading { terms, depth, scene, request }
                if terms.iter().all(|p| p.is_ready(gpu)) && depth.is_ready(gpu) =>
            {
                let [yours, reference] = terms.map(taken);
                let (yours, reference) = (yours?, reference?);
                let depth = depth.take().map_err(|e| e.to_string())?;
                let casting = Casting::new(assets, &scene, &request, depth, &reference)?;
                Ok(Stage::Casting { casting: Box::new(casting), terms: Box::new([yours, reference]) })
            }
            Stage::Casting { mut casting, terms } => {
                if !casting.cast(RAYS_A_POLL) {
                    return Ok(Stage::Casting { casting, terms });
                }
                let [yours, reference] = &*terms;
                Ok(Stage::Judged(Box::new(judge::against_visibility(&casting.finish(), [yours, reference], None))))
            }
            stage => Ok(stage),
        }
    }
}
