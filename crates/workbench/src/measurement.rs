//! How wrong the pictures on screen are, and what they cost: the shadow term of each side
//! against exact visibility, ray-cast from every pixel to the light as the sweep measures it,
//! and the frame's time with the same parameters. Computed by the driver off the UI's way,
//! for the latest picture the camera rests on.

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

/// Both sides of one picture pair measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    pub yours: ShadowError,
    pub reference: ShadowError,
    /// Milliseconds of a frame of the final image with these parameters (multisampling off,
    /// the shadow map drawn again, as the sweep times it), yours and the reference's.
    pub yours_ms: f64,
    pub reference_ms: f64,
    /// Where your picture is wrong: acne in [`ACNE`], missing shadow in [`MISSING`], the rest
    /// clear; the picture's size.
    pub marks: image::RgbaImage,
}

/// A measurement, or why the pictures could not be measured.
pub type MeasureResult = Result<Box<Measurement>, String>;

/// The colour of acne on the marks.
pub const ACNE: [u8; 4] = [230, 40, 40, 255];
/// The colour of a missing shadow on the marks.
pub const MISSING: [u8; 4] = [40, 120, 255, 255];
