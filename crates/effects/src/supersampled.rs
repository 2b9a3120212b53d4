//! The measurement of a lab with a texture against its picture at 16 samples a pixel
//! (`shadelab_sweep::supersampled`), the same on both platforms: natively drawn and read back
//! at once ([`Executor::to_measure`](crate::Executor::to_measure)), in the page read back
//! without waiting ([`PendingMeasure`]).

use shadelab_render::target::PendingImage;
use shadelab_render::{FloatImage, Gpu, Msaa, RenderError, RenderRequest, View};
use shadelab_sweep::supersampled;
use shadelab_workbench::{ACNE, Errors, Measurement};

/// The luminance error at which a mark is opaque: a quarter of the way from black to white.
const OPAQUE_ERROR: f64 = 0.25;

/// The request of the pictures measured of `request`: the whole final image without
/// multisampling, as the sweep draws it.
pub(crate) fn measured(request: &RenderRequest) -> RenderRequest {
    RenderRequest {
        view: View::Final,
        msaa: Msaa::Off,
        crop: None,
        read_depth: false,
        read_shadow_map: false,
        ..request.clone()
    }
}

/// Your picture's and the reference's errors against `truth`, and where yours is wrong: in
/// [`ACNE`]'s colour, as opaque as the error is large; with the frames' times where known.
pub(crate) fn judge([yours, reference]: [&FloatImage; 2], truth: &[f64], frame_ms: Option<[f64; 2]>) -> Measurement {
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

/// The student's message for a picture their code could not draw.
pub(crate) fn yours_failed(e: RenderError) -> String {
    match e {
        RenderError::NoShaders => "your shaders have not compiled yet".to_owned(),
        e => e.to_string(),
    }
}

/// Both sides' pictures and the truth's, on their way back from the GPU, for a driver that
/// must not wait (the page). The frames are not timed: a browser answers that work is done
/// only after a delay of its own, so [`Measurement::frame_ms`] is `None`.
pub struct PendingMeasure {
    /// Yours, the reference's, the truth's.
    pictures: [PendingImage; 3],
}

impl PendingMeasure {
    pub(crate) fn new(pictures: [PendingImage; 3]) -> Self {
        Self { pictures }
    }

    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        self.pictures.iter().all(|p| p.is_ready(gpu))
    }

    /// The measurement, once [`Self::is_ready`].
    pub fn take(self) -> Result<Measurement, String> {
        let [yours, reference, big] = self.pictures.map(|p| p.take().map_err(|e| e.to_string()));
        let (yours, reference) = (yours?, reference?);
        Ok(judge([&yours, &reference], &supersampled::truth_of(&big?), None))
    }
}
