//! Each side's pictures judged against their lab's truth, the same on both platforms: the
//! native measurement ([`ToMeasure`](crate::ToMeasure), on a thread that may wait) and the
//! page's ([`PendingMeasure`](crate::PendingMeasure), without waiting).

use shadelab_render::{FloatImage, Msaa, RenderError, RenderRequest, View};
use shadelab_sweep::shadow::{Pixel, Visibility, Wrong};
use shadelab_sweep::supersampled;
use shadelab_workbench::{ACNE, Errors, MISSING, Measurement, ShadowError, Truth};

/// The luminance error at which a mark of the supersampled measurement is opaque: a quarter of
/// the way from black to white.
const OPAQUE_ERROR: f64 = 0.25;

/// The request of the pictures measured of `request` against `truth`, as the sweeps draw them
/// (multisampling off, the whole picture): the shadow term with the camera's depth against
/// visibility, the final image against the supersampled picture.
pub(crate) fn measured(request: &RenderRequest, truth: Truth) -> RenderRequest {
    let (view, read_depth) = match truth {
        Truth::Visibility => (View::ShadowTerm, true),
        Truth::Supersampled => (View::Final, false),
    };
    RenderRequest { view, msaa: Msaa::Off, crop: None, read_depth, read_shadow_map: false, ..request.clone() }
}

/// The student's message for a picture their code could not draw.
pub(crate) fn yours_failed(e: RenderError) -> String {
    match e {
        RenderError::NoShaders => "your shaders have not compiled yet".to_owned(),
        e => e.to_string(),
    }
}

/// Your shadow term's and the reference's against exact `visibility`: each side's wrong pixels
/// counted, and yours marked (acne in [`ACNE`], missing shadow in [`MISSING`]).
pub(crate) fn against_visibility(
    visibility: &Visibility,
    [yours, reference]: [&FloatImage; 2],
    frame_ms: Option<[f64; 2]>,
) -> Measurement {
    let error = |term: &FloatImage| {
        let c = visibility.classify(term);
        ShadowError { pixels: c.pixels, acne: c.false_shadow, missing: c.missing_shadow, rmse: c.rmse() }
    };
    let mut marks = image::RgbaImage::new(yours.width, yours.height);
    for (mark, pixel) in marks.pixels_mut().zip(visibility.pixels(yours)) {
        match pixel {
            Pixel::Judged(Some(Wrong::FalseShadow), _) => mark.0 = ACNE,
            Pixel::Judged(Some(Wrong::MissingShadow), _) => mark.0 = MISSING,
            _ => {}
        }
    }
    Measurement { errors: Errors::Visibility { yours: error(yours), reference: error(reference) }, frame_ms, marks }
}

/// Your picture's and the reference's luminance errors against `truth`, the supersampled
/// picture's ([`supersampled::truth`]), and where yours is wrong: in [`ACNE`]'s colour, as
/// opaque as the error is large.
pub(crate) fn against_supersampled(
    [yours, reference]: [&FloatImage; 2],
    truth: &[f64],
    frame_ms: Option<[f64; 2]>,
) -> Measurement {
    let mut marks = image::RgbaImage::new(yours.width, yours.height);
    for ((mark, pixel), truth) in marks.pixels_mut().zip(&yours.pixels).zip(truth) {
        let error = (shadelab_sweep::luminance(*pixel) - truth).abs() / OPAQUE_ERROR;
        let [r, g, b, _] = ACNE;
        mark.0 = [r, g, b, (error.min(1.0) * 255.0).round() as u8];
    }
    let errors = Errors::Supersampled {
        yours: supersampled::luminance_rmse(yours, truth),
        reference: supersampled::luminance_rmse(reference, truth),
    };
    Measurement { errors, frame_ms, marks }
}
