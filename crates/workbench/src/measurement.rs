//! How wrong the pictures on screen are, and what they cost, each side against the truth the
//! sweep measures its lab's against: a lab with shadows, its shadow term against exact
//! visibility (ray-cast from every pixel to the light); a lab with a texture, the picture's
//! luminance against the same picture supersampled at the texture's full size. With the
//! frame's time at the same parameters. Computed by the driver off the UI's way, for the
//! latest picture the camera rests on.

use shadelab_render::Lab;

/// What a lab's pictures are measured against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Truth {
    /// Exact visibility, a ray from every pixel to the light: a lab whose light casts shadows.
    Visibility,
    /// The same picture at 16 samples a pixel with the texture at its full size: a lab that
    /// samples a texture (its size and filtering are what it teaches).
    Supersampled,
}

impl Truth {
    /// The truth of `lab`'s pictures; `None` for a lab with neither shadows nor a texture.
    pub fn of(lab: Lab) -> Option<Truth> {
        if lab.has_shadow_map() { Some(Truth::Visibility) } else { lab.texture().map(|_| Truth::Supersampled) }
    }
}

/// A shadow term against exact visibility, over the pixels judged (surfaces facing the light).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShadowError {
    pub pixels: usize,
    /// Shadowed in the picture, lit in truth: acne.
    pub acne: usize,
    /// Lit in the picture, shadowed in truth: peter-panning and light leaks.
    pub missing: usize,
    /// The root of the mean squared visibility error (0 lit, 1 shadowed, PCF in between).
    pub rmse: f64,
}

impl ShadowError {
    /// The share of judged pixels with acne.
    pub fn acne_share(&self) -> f64 {
        self.acne as f64 / self.pixels.max(1) as f64
    }

    /// The share of judged pixels lit where they are shadowed.
    pub fn missing_share(&self) -> f64 {
        self.missing as f64 / self.pixels.max(1) as f64
    }
}

/// Each side's error, against the truth of its lab.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Errors {
    /// Against exact visibility (a lab whose light casts shadows).
    Visibility { yours: ShadowError, reference: ShadowError },
    /// The root of the mean squared luminance error against the picture supersampled (a
    /// lab with a texture and no shadows).
    Supersampled { yours: f64, reference: f64 },
}

/// Both sides of one picture pair measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    pub errors: Errors,
    /// Milliseconds of a frame of the final image with these parameters (multisampling off,
    /// the shadow map drawn again, as the sweep times it), yours and the reference's; `None`
    /// where the frames cannot be timed (the page: a browser says that work is done only
    /// after a delay of its own).
    pub frame_ms: Option<[f64; 2]>,
    /// Where your picture is wrong, the rest clear; the picture's size. Against visibility:
    /// acne in [`ACNE`], missing shadow in [`MISSING`]; against the supersampled picture,
    /// [`ACNE`]'s colour as opaque as the error is large.
    pub marks: image::RgbaImage,
}

impl Measurement {
    /// Yours and the reference's RMSE.
    pub fn rmse(&self) -> [f64; 2] {
        match self.errors {
            Errors::Visibility { yours, reference } => [yours.rmse, reference.rmse],
            Errors::Supersampled { yours, reference } => [yours, reference],
        }
    }

    /// Yours and the reference's shadow errors, against visibility.
    pub fn shadow(&self) -> Option<[ShadowError; 2]> {
        match self.errors {
            Errors::Visibility { yours, reference } => Some([yours, reference]),
            Errors::Supersampled { .. } => None,
        }
    }
}

/// A measurement, or why the pictures could not be measured.
pub type MeasureResult = Result<Box<Measurement>, String>;

/// The colour of acne on the marks.
pub const ACNE: [u8; 4] = [230, 40, 40, 255];
/// The colour of a missing shadow on the marks.
pub const MISSING: [u8; 4] = [40, 120, 255, 255];
