//! Comparing a student's render with the reference's, in the unit of what the render shows.
//!
//! A task's verdict follows from a tolerance in the unit of the quantity the task computes:
//! the shadow coefficient for the shadow tasks, the light's depth for the light's view, degrees
//! for a lookup direction, and FLIP (NVIDIA's perceptual difference, as wgpu's own image tests
//! use it) only for the lit picture, where what matters is what a person sees.
//!
//! The reference is an envelope rather than one picture: where a task accepts a range of a
//! parameter (any depth bias from 5e-4 to 3e-3, say) the reference is rendered at the ends of
//! the range, and a student's pixel is right when it lies between them. Each pixel's error is
//! its distance to the envelope (per channel; zero inside it), so with one reference render it
//! is the ordinary difference.

use crate::manifest::{Output, Tolerance, Unit};
use serde::{Deserialize, Serialize};
use shadelab_render::FloatImage;

/// FLIP's viewing condition, its reference tool's default: a 0.7 m wide 4K monitor seen from
/// 0.7 m, about 67 pixels per degree.
const PIXELS_PER_DEGREE: f32 = flip_rs::DEFAULT_PPD;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Scores {
    pub unit: Unit,
    /// Mean error over the judged pixels.
    pub mean_error: f32,
    pub p95_error: f32,
    pub max_error: f32,
    /// Share of the judged pixels whose error exceeds the tolerance's per-pixel limit.
    pub differing_fraction: f32,
    /// Pixels the comparison looks at (the shadow term ignores background and surfaces facing
    /// away from the light).
    pub judged_pixels: usize,
    pub passed: bool,
}

pub struct Comparison {
    pub scores: Scores,
    /// Per-pixel errors in the output's unit; `None` where a pixel is not judged.
    pub errors: Vec<Option<f32>>,
    width: u32,
    height: u32,
    /// The error the heat map shows at full heat.
    full_heat: f32,
}

impl Comparison {
    /// Error per pixel, magma-coloured (black = same, yellow = twice the per-pixel limit or
    /// more; FLIP's own scale for FLIP). Made when asked for: most comparisons are never shown.
    pub fn heat_map(&self) -> image::RgbImage {
        let levels: Vec<f32> = self.errors.iter().map(|e| e.map_or(0.0, |e| e / self.full_heat)).collect();
        heat(self.width, self.height, &levels)
    }
}

/// What a shadow-term pixel shows.
#[derive(Clone, Copy, Debug, PartialEq)]
enum TermPixel {
    Coefficient(f32),
    /// Background, or a surface facing away from the light: the coefficient cannot matter.
    Ignored,
    /// NaN, or a colour the view never writes.
    Garbage,
}

/// The colours of a render that carry no quantity: the scene's clear colour, and what the
/// shadow-term view writes where the coefficient cannot matter.
#[derive(Clone, Copy, Debug)]
pub struct Background {
    /// Both as the half-float target holds them, the form a render's pixels are in.
    clear: [f32; 3],
    dont_care: [f32; 3],
}

impl Background {
    pub fn new(clear: [f32; 3]) -> Self {
        let as_target = |c: [f32; 3]| c.map(|v| half::f16::from_f64(f64::from(v)).to_f32());
        Self { clear: as_target(clear), dont_care: as_target(shadelab_render::SHADOW_TERM_DONT_CARE) }
    }

    fn term(&self, p: [f32; 4]) -> TermPixel {
        let rgb = [p[0], p[1], p[2]];
        if rgb == self.clear || rgb == self.dont_care {
            TermPixel::Ignored
        } else if p[0] == p[1] && p[1] == p[2] && (0.0..=1.0).contains(&p[0]) {
            TermPixel::Coefficient(p[0])
        } else {
            TermPixel::Garbage
        }
    }
}

/// Compares `student` with the envelope of `references` (one render or several, all of one
/// size) as `output` says, under `tolerance`.
pub fn compare(
    output: Output,
    references: &[&FloatImage],
    student: &FloatImage,
    tolerance: &Tolerance,
    background: Background,
) -> Comparison {
    let first = references.first().expect("a comparison needs a reference");
    // A render that is not a mip-level picture (a known mistake that changes the colours
    // themselves, compared with a student's for a hint) has no levels to compare: it is
    // compared as the picture it is.
    if output == Output::MipLevel {
        let decoded = first.pixels.iter().filter(|p| mip_level(**p).is_some()).count();
        if decoded * 10 < first.pixels.len() * 9 {
            return compare(Output::Final, references, student, &Output::Final.default_tolerance(), background);
        }
    }
    assert!(
        references.iter().all(|r| (r.width, r.height) == (student.width, student.height))
            && (first.width, first.height) == (student.width, student.height),
        "compared images differ in size"
    );
    let unit = output.unit();
    let errors = match output {
        Output::Final => flip_errors(references, student).into_iter().map(Some).collect(),
        Output::ShadowTerm => shadow_term_errors(references, student, background),
        Output::DepthMap => scalar_errors(references, student),
        Output::Colour => colour_errors(references, student),
        Output::MipLevel => level_errors(references, student),
        Output::Direction => direction_errors(references, student, |p| [p[0], p[1], p[2]]),
        Output::SampledDirection => {
            direction_errors(references, student, |p| [2.0 * p[0] - 1.0, 2.0 * p[1] - 1.0, 2.0 * p[2] - 1.0])
        }
    };
    let mut judged: Vec<f32> = errors.iter().flatten().copied().collect();
    let n = judged.len();
    let mean_error = if n == 0 { 0.0 } else { (judged.iter().map(|&e| f64::from(e)).sum::<f64>() / n as f64) as f32 };
    let max_error = judged.iter().copied().max_by(f32::total_cmp).unwrap_or(0.0);
    let differing = judged.iter().filter(|&&e| e > tolerance.pixel).count();
    // The 95th percentile is the one order statistic needed: selected, not sorted for.
    let p95_error = if n == 0 {
        0.0
    } else {
        *judged.select_nth_unstable_by(((n - 1) as f64 * 0.95).round() as usize, f32::total_cmp).1
    };
    let differing_fraction = if n == 0 { 0.0 } else { differing as f32 / n as f32 };
    let passed = mean_error <= tolerance.mean && differing_fraction <= tolerance.fraction;
    let scores = Scores { unit, mean_error, p95_error, max_error, differing_fraction, judged_pixels: n, passed };
    let full_heat = if output == Output::Final { 1.0 } else { 2.0 * tolerance.pixel };
    Comparison { scores, errors, width: student.width, height: student.height, full_heat }
}

/// Per channel, the smallest and largest value the references give a pixel.
fn envelope(references: &[&FloatImage], i: usize) -> ([f32; 4], [f32; 4]) {
    let mut lo = references[0].pixels[i];
    let mut hi = lo;
    for r in &references[1..] {
        for c in 0..4 {
            lo[c] = lo[c].min(r.pixels[i][c]);
            hi[c] = hi[c].max(r.pixels[i][c]);
        }
    }
    (lo, hi)
}

/// How far `v` lies outside [lo, hi].
fn outside(v: f32, lo: f32, hi: f32) -> f32 {
    (lo - v).max(v - hi).max(0.0)
}

/// Channel differences up to this many 8-bit steps count as none. Pictures are compared as
/// the 8-bit display values they are shown as, so backends whose float results differ in the
/// last bits land one step apart at rounding boundaries; FLIP is sensitive enough in dark
/// colours that a whole image one step off scores a mean of 0.026 (an environment shown
/// through a constant direction, Vulkan lavapipe against GL llvmpipe).
const ROUNDING_STEPS: u8 = 1;

fn rgb8(image: &image::RgbaImage) -> flip_rs::RgbImage<u8> {
    let rgb: Vec<u8> = image.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    flip_rs::RgbImage::new(image.width() as usize, image.height() as usize, rgb)
        .expect("an RGB buffer of the picture's own size")
}

/// FLIP of the student's picture against the envelope's picture nearest to it: per channel,
/// the student's value clamped to the references' range, then one rounding step forgiven.
fn flip_errors(references: &[&FloatImage], student: &FloatImage) -> Vec<f32> {
    let refs: Vec<image::RgbaImage> = references.iter().map(|r| r.to_rgba8()).collect();
    let test = student.to_rgba8();
    let mut nearest = refs[0].clone();
    for (i, n) in nearest.pixels_mut().enumerate() {
        let (x, y) = (i as u32 % test.width(), i as u32 / test.width());
        let t = test.get_pixel(x, y);
        for c in 0..3 {
            let values = refs.iter().map(|r| r.get_pixel(x, y)[c]);
            let (lo, hi) = values.fold((u8::MAX, u8::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
            n[c] = t[c].clamp(lo, hi);
        }
    }
    flip_values(&nearest, &test, 1)
}

/// FLIP between two pictures, per pixel, with its heat map.
pub struct PictureDifference {
    pub errors: Vec<f32>,
    pub heat_map: image::RgbImage,
}

impl PictureDifference {
    pub fn mean(&self) -> f32 {
        (self.errors.iter().map(|&e| f64::from(e)).sum::<f64>() / self.errors.len().max(1) as f64) as f32
    }
}

/// FLIP between two pictures of one size, channel differences of up to `ROUNDING_STEPS`
/// forgiven.
pub fn flip_pictures(reference: &image::RgbaImage, test: &image::RgbaImage) -> PictureDifference {
    flip_pictures_in_bands(reference, test, 1)
}

/// [`flip_pictures`], the part of the pictures that differs cut into up to `bands` bands of
/// rows, each measured on a thread of its own: the same values, sooner where cores are free
/// (the workbench's difference view; the grader already runs one submission per core).
pub fn flip_pictures_in_bands(
    reference: &image::RgbaImage,
    test: &image::RgbaImage,
    bands: usize,
) -> PictureDifference {
    let errors = flip_values(reference, test, bands);
    let heat_map = heat(reference.width(), reference.height(), &errors);
    PictureDifference { errors, heat_map }
}

/// How many pixels away FLIP looks from a pixel: the wider of its two filters at our viewing
/// distance, sized as FLIP sizes them (Andersson et al. 2020): the colour filter reaches
/// 3 sqrt(0.04 / 2 pi^2) degrees, the edge and point filters 3 x 0.5 x 0.082 degrees.
fn flip_reach() -> u32 {
    let ppd = PIXELS_PER_DEGREE;
    let colour = (3.0 * (0.04 / (2.0 * std::f32::consts::PI.powi(2))).sqrt() * ppd).ceil();
    let feature = (3.0 * 0.5 * 0.082 * ppd).ceil();
    colour.max(feature) as u32
}

/// Rows `top..bottom` and columns `left..right` of a picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Window {
    left: u32,
    top: u32,
    right: u32,
    bottom: u32,
}

impl Window {
    /// The window `by` pixels wider on every side, within a `width` x `height` picture.
    fn grown(self, by: u32, width: u32, height: u32) -> Window {
        Window {
            left: self.left.saturating_sub(by),
            top: self.top.saturating_sub(by),
            right: self.right.saturating_add(by).min(width),
            bottom: self.bottom.saturating_add(by).min(height),
        }
    }

    fn cut(self, picture: &image::RgbaImage) -> image::RgbaImage {
        image::imageops::crop_imm(picture, self.left, self.top, self.right - self.left, self.bottom - self.top)
            .to_image()
    }
}

/// [`flip_pictures`]' values, without the heat map.
///
/// FLIP's value at a pixel depends on the two pictures only within [`flip_reach`] of it and
/// is exactly 0 where they agree there, so only the window around the pixels that differ is
/// measured: a picture `reach` beyond them on every side (clipped to the whole, where FLIP
/// repeats the edge as it does for the whole), of which the values within `reach` of them
/// are kept. Bands are cut the same way. The values are FLIP's of the whole pictures, bit
/// for bit (a unit test checks it).
fn flip_values(reference: &image::RgbaImage, test: &image::RgbaImage, bands: usize) -> Vec<f32> {
    assert_eq!(reference.dimensions(), test.dimensions(), "compared images differ in size");
    let (width, height) = reference.dimensions();
    let mut snapped = test.clone();
    let mut differing: Option<Window> = None;
    for (x, y, t) in snapped.enumerate_pixels_mut() {
        let r = reference.get_pixel(x, y);
        for (tc, rc) in t.0.iter_mut().zip(r.0) {
            if tc.abs_diff(rc) <= ROUNDING_STEPS {
                *tc = rc;
            }
        }
        if t.0[..3] != r.0[..3] {
            let w = differing.get_or_insert(Window { left: x, top: y, right: x + 1, bottom: y + 1 });
            *w = Window {
                left: w.left.min(x),
                top: w.top.min(y),
                right: w.right.max(x + 1),
                bottom: w.bottom.max(y + 1),
            };
        }
    }
    let mut errors = vec![0.0; (width * height) as usize];
    // FLIP of a picture against itself is 0 at every pixel: the common case of a right
    // answer, and the costliest part of comparing it.
    let Some(differing) = differing else { return errors };
    let reach = flip_reach();
    let kept = differing.grown(reach, width, height);
    let rows = kept.bottom - kept.top;
    let bands = (bands.max(1) as u32).min(rows.div_ceil(reach.max(1))).max(1);
    let band_rows = rows.div_ceil(bands);
    let keeps: Vec<Window> = (0..bands)
        .map(|band| kept.top + band * band_rows)
        .filter(|&top| top < kept.bottom)
        .map(|top| Window { top, bottom: (top + band_rows).min(kept.bottom), ..kept })
        .collect();
    let (last, others) = keeps.split_last().expect("at least one row differs");
    let measure = |keep: Window| (keep, flip_window(reference, &snapped, keep, reach));
    // One band is measured here: a browser's page has no threads to spawn.
    let measured: Vec<(Window, Vec<f32>)> = if others.is_empty() {
        vec![measure(*last)]
    } else {
        std::thread::scope(|scope| {
            let spawned: Vec<_> = others.iter().map(|&keep| scope.spawn(move || measure(keep))).collect();
            let mine = measure(*last);
            spawned.into_iter().map(|h| h.join().expect("FLIP of a band of rows")).chain([mine]).collect()
        })
    };
    for (keep, values) in measured {
        let span = (keep.right - keep.left) as usize;
        for (y, row) in (keep.top..keep.bottom).zip(values.chunks_exact(span)) {
            let from = (y * width + keep.left) as usize;
            errors[from..from + span].copy_from_slice(row);
        }
    }
    errors
}

/// FLIP's values at the pixels of `keep`, row by row, measured on the window `reach` beyond it.
fn flip_window(reference: &image::RgbaImage, test: &image::RgbaImage, keep: Window, reach: u32) -> Vec<f32> {
    let window = keep.grown(reach, reference.width(), reference.height());
    let values = flip_rs::ldr_flip(&rgb8(&window.cut(reference)), &rgb8(&window.cut(test)), PIXELS_PER_DEGREE)
        .expect("FLIP takes two 8-bit pictures of one size at its default viewing distance")
        .into_pixels();
    let stride = (window.right - window.left) as usize;
    let span = (keep.right - keep.left) as usize;
    (keep.top..keep.bottom)
        .flat_map(|y| {
            let from = (y - window.top) as usize * stride + (keep.left - window.left) as usize;
            values[from..from + span].iter().copied()
        })
        .collect()
}

/// The mean FLIP between two pictures (see [`flip_pictures`]).
pub fn flip_mean(reference: &image::RgbaImage, test: &image::RgbaImage) -> f32 {
    flip_pictures(reference, test).mean()
}

/// The heat map's colour of a FLIP value in [0, 1], for a legend beside it.
pub fn flip_colour(value: f32) -> [u8; 3] {
    /// FLIP's magma colour map in 8 bits, made once: a heat map looks up a colour per pixel.
    static MAGMA8: std::sync::LazyLock<[[u8; 3]; 256]> =
        std::sync::LazyLock::new(|| flip_rs::MAGMA.map(|c| c.map(|v| (v * 255.0).round() as u8)));
    MAGMA8[(value.clamp(0.0, 1.0) * 255.0 + 0.5) as usize]
}

/// How far apart two pictures of one size are at each pixel, cheaply: the largest of the three
/// channels' differences in display values, through FLIP's colour map by its square root (a
/// tenth of the range shows as a third of the scale, where FLIP would see it plainly). It
/// stands in for FLIP's heat map while the camera moves, in a millisecond where FLIP takes
/// tens; it says where the pictures differ, not how visibly.
pub fn colour_difference_heat_map(reference: &image::RgbaImage, test: &image::RgbaImage) -> image::RgbaImage {
    assert_eq!(reference.dimensions(), test.dimensions(), "two pictures of one size");
    // The colour of every difference of two 8-bit values, made once.
    static COLOURS: std::sync::LazyLock<[[u8; 4]; 256]> = std::sync::LazyLock::new(|| {
        std::array::from_fn(|d| {
            let [r, g, b] = flip_colour((d as f32 / 255.0).sqrt());
            [r, g, b, 255]
        })
    });
    let mut pixels = vec![0; reference.as_raw().len()];
    let pairs = reference.as_raw().chunks_exact(4).zip(test.as_raw().chunks_exact(4));
    for (out, (a, b)) in pixels.chunks_exact_mut(4).zip(pairs) {
        let d = a[0].abs_diff(b[0]).max(a[1].abs_diff(b[1])).max(a[2].abs_diff(b[2]));
        out.copy_from_slice(&COLOURS[usize::from(d)]);
    }
    image::RgbaImage::from_raw(reference.width(), reference.height(), pixels).expect("one colour per pixel")
}

/// Values in [0, 1] through FLIP's magma colour map, as FLIP's own tool shows its error maps.
fn heat(width: u32, height: u32, levels: &[f32]) -> image::RgbImage {
    let rgb = levels.iter().flat_map(|&v| flip_colour(v)).collect();
    image::RgbImage::from_raw(width, height, rgb).expect("one colour per level")
}

fn shadow_term_errors(references: &[&FloatImage], student: &FloatImage, background: Background) -> Vec<Option<f32>> {
    (0..student.pixels.len())
        .map(|i| {
            let mut range: Option<(f32, f32)> = None;
            for r in references {
                match background.term(r.pixels[i]) {
                    TermPixel::Coefficient(v) => {
                        range = Some(range.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
                    }
                    // Where a reference shows no coefficient, the pixel is not judged.
                    TermPixel::Ignored | TermPixel::Garbage => return None,
                }
            }
            let (lo, hi) = range?;
            Some(match background.term(student.pixels[i]) {
                TermPixel::Coefficient(v) => outside(v, lo, hi),
                TermPixel::Ignored | TermPixel::Garbage => Unit::Coefficient.worst(),
            })
        })
        .collect()
}

/// One value per pixel, in the red channel (the depth view's distance from the light).
fn scalar_errors(references: &[&FloatImage], student: &FloatImage) -> Vec<Option<f32>> {
    (0..student.pixels.len())
        .map(|i| {
            let (lo, hi) = envelope(references, i);
            let v = student.pixels[i][0];
            Some(if v.is_finite() { outside(v, lo[0], hi[0]) } else { Unit::DepthRange.worst() })
        })
        .collect()
}

/// The largest channel's distance to the envelope, in displayed values (clamped to 0..1, as
/// the screen shows them).
fn colour_errors(references: &[&FloatImage], student: &FloatImage) -> Vec<Option<f32>> {
    (0..student.pixels.len())
        .map(|i| {
            let (lo, hi) = envelope(references, i);
            let p = student.pixels[i];
            Some((0..3).fold(0.0f32, |worst, c| {
                let shown = |v: f32| v.clamp(0.0, 1.0);
                let e = if p[c].is_nan() {
                    Unit::Display.worst()
                } else {
                    outside(shown(p[c]), shown(lo[c]), shown(hi[c]))
                };
                worst.max(e)
            }))
        })
        .collect()
}

/// The mip level a pixel of the mip-level view shows: the level colours (see
/// `shadelab_render::texture::MIP_COLOURS`) blend linearly between neighbouring levels under
/// trilinear filtering, so a pixel is `k + f` where it lies on the segment from level `k`'s
/// colour to level `k + 1`'s. `None` for a colour on no segment (NaN, or not a level colour,
/// such as one whose channels a mistake swapped).
pub fn mip_level(p: [f32; 4]) -> Option<f32> {
    let palette = shadelab_render::texture::MIP_COLOURS.map(|c| glam::Vec3::from(c.map(|v| f32::from(v) / 255.0)));
    let colour = glam::Vec3::new(p[0], p[1], p[2]);
    if !colour.is_finite() {
        return None;
    }
    let mut best: Option<(f32, f32)> = None;
    for k in 0..palette.len() - 1 {
        let (a, b) = (palette[k], palette[k + 1]);
        let f = ((colour - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        let distance = (a + (b - a) * f - colour).length();
        if best.is_none_or(|(d, _)| distance < d) {
            best = Some((distance, k as f32 + f));
        }
    }
    // The view's pixels are exact blends of two level colours up to 8-bit texels and float
    // filtering (about 1/255); a colour farther from every segment is not a level.
    best.filter(|(d, _)| *d < 0.01).map(|(_, level)| level)
}

fn level_errors(references: &[&FloatImage], student: &FloatImage) -> Vec<Option<f32>> {
    (0..student.pixels.len())
        .map(|i| {
            let levels: Vec<f32> = references.iter().filter_map(|r| mip_level(r.pixels[i])).collect();
            if levels.len() != references.len() {
                return None;
            }
            let (lo, hi) = levels.iter().fold((f32::MAX, f32::MIN), |(lo, hi), &l| (lo.min(l), hi.max(l)));
            Some(mip_level(student.pixels[i]).map_or(Unit::Levels.worst(), |l| outside(l, lo, hi)))
        })
        .collect()
}

/// The angle between the student's direction and the nearest direction of the envelope.
fn direction_errors(
    references: &[&FloatImage],
    student: &FloatImage,
    decode: impl Fn([f32; 4]) -> [f32; 3],
) -> Vec<Option<f32>> {
    (0..student.pixels.len())
        .map(|i| {
            let d = glam::Vec3::from(decode(student.pixels[i]));
            let mut lo = glam::Vec3::from(decode(references[0].pixels[i]));
            let mut hi = lo;
            for r in &references[1..] {
                let v = glam::Vec3::from(decode(r.pixels[i]));
                (lo, hi) = (lo.min(v), hi.max(v));
            }
            let nearest = d.clamp(lo, hi);
            let (a, b) = (d.normalize_or_zero(), nearest.normalize_or_zero());
            Some(if a == glam::Vec3::ZERO || b == glam::Vec3::ZERO || !a.is_finite() {
                Unit::Degrees.worst()
            } else {
                // Accurate for small angles and exactly zero for equal vectors, where acos of a
                // dot product is neither.
                (2.0 * (a - b).length().atan2((a + b).length())).to_degrees()
            })
        })
        .collect()
}

/// How the shadow differs, from two shadow-term renders (the coefficient where it matters):
/// what a student can act on.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ShadowRegions {
    /// Pixels the reference shows in shadow.
    pub reference_shadow: usize,
    /// Of those, the share the student lights.
    pub missing_shadow: f32,
    /// Of the reference's lit pixels, the share the student shadows.
    pub false_shadow: f32,
}

impl ShadowRegions {
    pub fn new(reference: &FloatImage, test: &FloatImage, background: Background) -> Self {
        let (mut shadow, mut lit, mut missing, mut extra) = (0usize, 0usize, 0usize, 0usize);
        for (r, t) in reference.pixels.iter().zip(&test.pixels) {
            let TermPixel::Coefficient(r) = background.term(*r) else { continue };
            let in_shadow = match background.term(*t) {
                TermPixel::Coefficient(t) => t < 0.5,
                _ => r >= 0.5,
            };
            if r < 0.5 {
                shadow += 1;
                missing += usize::from(!in_shadow);
            } else {
                lit += 1;
                extra += usize::from(in_shadow);
            }
        }
        let share = |n: usize, of: usize| if of == 0 { 0.0 } else { n as f32 / of as f32 };
        Self { reference_shadow: shadow, missing_shadow: share(missing, shadow), false_shadow: share(extra, lit) }
    }

    pub fn describe(&self) -> Option<String> {
        let pct = |f: f32| (f * 100.0).round();
        let mut parts = Vec::new();
        if self.missing_shadow >= 0.01 {
            parts.push(format!("{}% of the reference's shadow pixels are lit", pct(self.missing_shadow)));
        }
        if self.false_shadow >= 0.01 {
            parts.push(format!("{}% of its lit pixels are in shadow", pct(self.false_shadow)));
        }
        (!parts.is_empty()).then(|| format!("shadow region differs: {}", parts.join(", ")))
    }
}

/// Where the pixels over the per-pixel limit are: their share, bounding box and the largest
/// error, in words.
pub fn describe_difference(comparison: &Comparison, width: u32, tolerance: &Tolerance) -> Option<String> {
    let mut bounds: Option<(u32, u32, u32, u32)> = None;
    let mut count = 0;
    for (i, e) in comparison.errors.iter().enumerate() {
        if e.is_some_and(|e| e > tolerance.pixel) {
            count += 1;
            let (x, y) = (i as u32 % width, i as u32 / width);
            bounds = Some(match bounds {
                None => (x, y, x, y),
                Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
            });
        }
    }
    let s = &comparison.scores;
    let Some((x0, y0, x1, y1)) = bounds else {
        return Some(format!("the mean error, {}, is above the limit", s.unit.show(s.mean_error)));
    };
    let share = 100.0 * count as f32 / s.judged_pixels.max(1) as f32;
    Some(format!(
        "{share:.1}% of pixels differ by more than {}, within x {x0}..{x1}, y {y0}..{y1} (at most {})",
        s.unit.show(tolerance.pixel),
        s.unit.show(s.max_error)
    ))
}

/// What a render shows when it carries (almost) no information, in words: an empty depth
/// map, no shadow or all shadow, one direction or one colour everywhere. Many different
/// mistakes give such a picture, so it names none of them.
pub fn degenerate(output: Output, image: &FloatImage, background: Background) -> Option<&'static str> {
    if image.pixels.iter().all(|p| p.iter().take(3).any(|c| !c.is_finite())) {
        return Some("every pixel is NaN or infinite");
    }
    let first = image.pixels[0];
    let flat = image.pixels.iter().all(|p| (0..3).all(|c| (p[c] - first[c]).abs() <= 1.0 / 255.0));
    let specific = match output {
        Output::DepthMap => {
            let drawn: Vec<f32> =
                image.pixels.iter().filter(|p| [p[0], p[1], p[2]] != background.clear).map(|p| p[0]).collect();
            (drawn.iter().all(|&d| d >= 0.999))
                .then_some("the light's depth map is empty: the light sees nothing between its near and far planes")
        }
        Output::ShadowTerm => {
            let values: Vec<f32> = image
                .pixels
                .iter()
                .filter_map(|p| match background.term(*p) {
                    TermPixel::Coefficient(v) => Some(v),
                    _ => None,
                })
                .collect();
            if values.iter().all(|&v| v >= 0.999) {
                Some("nothing is in shadow: every surface facing the light is lit")
            } else if values.iter().all(|&v| v <= 0.001) {
                Some("everything is in shadow: no surface facing the light is lit")
            } else {
                None
            }
        }
        Output::MipLevel => {
            let levels: Vec<f32> = image.pixels.iter().filter_map(|p| mip_level(*p)).collect();
            let (lo, hi) = levels.iter().fold((f32::MAX, f32::MIN), |(lo, hi), &l| (lo.min(l), hi.max(l)));
            (levels.len() == image.pixels.len() && hi - lo < 0.01).then_some("every pixel reads the same mip level")
        }
        Output::Direction | Output::SampledDirection if flat => Some("every pixel has the same direction"),
        Output::Direction | Output::SampledDirection | Output::Final | Output::Colour => None,
    };
    specific.or(flat.then_some("the picture is one flat colour"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An image as a render target holds it: every channel a half float.
    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> [f32; 4]) -> FloatImage {
        let half = |p: [f32; 4]| p.map(|c| half::f16::from_f32(c).to_f32());
        let pixels = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| half(f(x, y))).collect();
        FloatImage { width: w, height: h, pixels }
    }

    fn bg() -> Background {
        Background::new([0.9, 0.9, 0.9])
    }

    #[test]
    fn pictures_alike_to_a_rounding_step_skip_flip_with_its_own_answer() {
        let a = image(64, 48, |x, y| [x as f32 / 64.0, y as f32 / 48.0, ((x * y) % 7) as f32 / 7.0, 1.0]).to_rgba8();
        // One 8-bit step off in a checkerboard of pixels, alpha anything: the same picture.
        let mut b = a.clone();
        for (i, p) in b.pixels_mut().enumerate() {
            if i % 2 == 0 {
                p.0[0] = p.0[0].saturating_add(1);
            }
            p.0[3] = 7;
        }
        let shortcut = flip_pictures(&a, &b);
        let full = flip_rs::ldr_flip(&rgb8(&a), &rgb8(&a), PIXELS_PER_DEGREE).unwrap().into_pixels();
        assert!(full.iter().all(|&e| e == 0.0), "FLIP of a picture against itself is 0");
        assert_eq!(shortcut.errors, full);
        assert_eq!(shortcut.heat_map, heat(a.width(), a.height(), &full));
        // Two steps off is a difference, measured by FLIP.
        b.pixels_mut().next().unwrap().0[0] = a.pixels().next().unwrap().0[0].wrapping_add(40);
        assert!(flip_pictures(&a, &b).errors[0] > 0.0);
    }

    #[test]
    fn flip_of_the_part_that_differs_and_of_bands_is_flip_of_the_whole() {
        // A picture with gradients, hard edges and noise, and copies of it changed in spots:
        // one pixel inside, one at each corner, a block on the right edge, two far apart, all.
        let (w, h) = (97, 83);
        let noise = |x: u32, y: u32| ((x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663)) % 256) as f32 / 255.0;
        let a = image(w, h, |x, y| {
            let edge = if (x / 13 + y / 11) % 2 == 0 { 0.2 } else { 0.0 };
            [x as f32 / w as f32 * 0.6 + edge, 0.3 + 0.4 * noise(x, y), y as f32 / h as f32, 1.0]
        })
        .to_rgba8();
        let spots: [&[(u32, u32)]; 6] = [
            &[(48, 40)],
            &[(0, 0), (w - 1, 0), (0, h - 1), (w - 1, h - 1)],
            &[(w - 1, 30), (w - 2, 31), (w - 3, 32), (w - 1, 33)],
            &[(5, 70), (90, 8)],
            &[(30, 0), (31, 1)],
            &[],
        ];
        for (case, spots) in spots.iter().enumerate() {
            let mut b = a.clone();
            for p in b.pixels_mut().filter(|_| spots.is_empty()) {
                p.0[1] = p.0[1].wrapping_add(100);
            }
            for &(x, y) in spots.iter() {
                b.get_pixel_mut(x, y).0 = [250, 10, 128, 255];
            }
            let whole = flip_rs::ldr_flip(&rgb8(&a), &rgb8(&b), PIXELS_PER_DEGREE).unwrap().into_pixels();
            for bands in [1, 2, 3, 7] {
                let errors = flip_pictures_in_bands(&a, &b, bands).errors;
                let bits = |v: &[f32]| v.iter().map(|e| e.to_bits()).collect::<Vec<_>>();
                assert!(bits(&errors) == bits(&whole), "case {case}, {bands} bands: not FLIP's values of the whole");
            }
            assert!(whole.iter().any(|&e| e > 0.0), "case {case}: the change is measured");
        }
    }

    #[test]
    fn identical_pictures_pass_and_inverted_fail() {
        let a = image(32, 32, |x, y| [x as f32 / 32.0, y as f32 / 32.0, 0.4, 1.0]);
        let tolerance = Output::Final.default_tolerance();
        let same = compare(Output::Final, &[&a], &a, &tolerance, bg());
        assert!(same.scores.passed && same.scores.mean_error == 0.0);
        let inverted = image(32, 32, |x, y| {
            let p = a.pixel(x, y);
            [1.0 - p[0], 1.0 - p[1], 1.0 - p[2], 1.0]
        });
        let c = compare(Output::Final, &[&a], &inverted, &tolerance, bg());
        assert!(!c.scores.passed && c.scores.differing_fraction > 0.5);
    }

    #[test]
    fn one_rounding_step_is_no_difference_and_two_are() {
        let step = |k: f32| image(64, 64, move |_, _| [(42.0 + k) / 255.0, 47.0 / 255.0, (69.0 + k) / 255.0, 1.0]);
        let tolerance = Output::Final.default_tolerance();
        assert_eq!(compare(Output::Final, &[&step(0.0)], &step(1.0), &tolerance, bg()).scores.mean_error, 0.0);
        assert!(compare(Output::Final, &[&step(0.0)], &step(2.0), &tolerance, bg()).scores.mean_error > 0.0);
    }

    #[test]
    fn a_pixel_between_the_envelopes_ends_has_no_error() {
        let tolerance = Output::ShadowTerm.default_tolerance();
        let lo = image(4, 1, |x, _| if x < 2 { [0.0, 0.0, 0.0, 1.0] } else { [1.0; 4] });
        let hi = image(4, 1, |x, _| if x < 1 { [0.0, 0.0, 0.0, 1.0] } else { [1.0; 4] });
        // Shadowed where both ends are, lit where both are, either where they disagree.
        let between = image(4, 1, |x, _| if x == 0 { [0.0, 0.0, 0.0, 1.0] } else { [1.0; 4] });
        let c = compare(Output::ShadowTerm, &[&lo, &hi], &between, &tolerance, bg());
        assert_eq!(c.scores.max_error, 0.0);
        let outside = image(4, 1, |_, _| [1.0; 4]);
        let c = compare(Output::ShadowTerm, &[&lo, &hi], &outside, &tolerance, bg());
        assert_eq!((c.scores.max_error, c.scores.differing_fraction), (1.0, 0.25));
    }

    #[test]
    fn the_shadow_term_ignores_background_and_dont_care_pixels() {
        let dont_care = shadelab_render::SHADOW_TERM_DONT_CARE;
        let reference = image(3, 1, |x, _| match x {
            0 => [0.9, 0.9, 0.9, 1.0],
            1 => [dont_care[0], dont_care[1], dont_care[2], 1.0],
            _ => [1.0; 4],
        });
        let student = image(3, 1, |_, _| [0.0, 0.0, 0.0, 1.0]);
        let c = compare(Output::ShadowTerm, &[&reference], &student, &Output::ShadowTerm.default_tolerance(), bg());
        assert_eq!(c.scores.judged_pixels, 1);
        assert_eq!(c.errors[..2], [None, None]);
    }

    #[test]
    fn directions_are_compared_in_degrees() {
        let reference = image(2, 1, |_, _| [0.0, 0.0, 1.0, 1.0]);
        let a = 1f32.to_radians();
        let student = image(2, 1, |x, _| if x == 0 { [a.sin(), 0.0, a.cos(), 1.0] } else { [0.0, 0.0, -1.0, 1.0] });
        let c = compare(Output::Direction, &[&reference], &student, &Output::Direction.default_tolerance(), bg());
        assert!((c.errors[0].unwrap() - 1.0).abs() < 1e-3, "{:?}", c.errors);
        assert!((c.errors[1].unwrap() - 180.0).abs() < 1e-3);
        let nan = image(2, 1, |_, _| [f32::NAN, 0.0, 0.0, 1.0]);
        let c = compare(Output::Direction, &[&reference], &nan, &Output::Direction.default_tolerance(), bg());
        assert_eq!(c.scores.max_error, 180.0);
    }

    #[test]
    fn mip_level_colours_decode_to_their_level_and_blends_between() {
        let palette = shadelab_render::texture::MIP_COLOURS.map(|c| c.map(|v| f32::from(v) / 255.0));
        for (k, c) in palette.iter().enumerate() {
            let level = mip_level([c[0], c[1], c[2], 1.0]).unwrap();
            assert!((level - k as f32).abs() < 1e-4, "level {k} read as {level}");
        }
        let (a, b) = (palette[2], palette[3]);
        let blend = [0.7 * a[0] + 0.3 * b[0], 0.7 * a[1] + 0.3 * b[1], 0.7 * a[2] + 0.3 * b[2], 1.0];
        assert!((mip_level(blend).unwrap() - 2.3).abs() < 1e-3);
        assert_eq!(mip_level([f32::NAN, 0.0, 0.0, 1.0]), None);
    }

    #[test]
    fn shadow_regions_count_both_ways() {
        let reference = image(4, 1, |x, _| if x < 2 { [0.0, 0.0, 0.0, 1.0] } else { [1.0; 4] });
        let test = image(4, 1, |x, _| if x == 0 || x == 3 { [0.0, 0.0, 0.0, 1.0] } else { [1.0; 4] });
        let r = ShadowRegions::new(&reference, &test, bg());
        assert_eq!(r.reference_shadow, 2);
        assert_eq!((r.missing_shadow, r.false_shadow), (0.5, 0.5));
        assert!(r.describe().unwrap().contains("50% of the reference's shadow pixels are lit"));
    }

    #[test]
    fn degenerate_pictures_are_told_apart_from_informative_ones() {
        let lit = image(4, 1, |x, _| if x == 0 { [0.9, 0.9, 0.9, 1.0] } else { [1.0; 4] });
        assert!(degenerate(Output::ShadowTerm, &lit, bg()).unwrap().starts_with("nothing is in shadow"));
        let some = image(4, 1, |x, _| if x == 1 { [0.0, 0.0, 0.0, 1.0] } else { [1.0; 4] });
        assert_eq!(degenerate(Output::ShadowTerm, &some, bg()), None);
        let empty_map = image(4, 1, |x, _| if x == 0 { [0.9, 0.9, 0.9, 1.0] } else { [1.0; 4] });
        assert!(degenerate(Output::DepthMap, &empty_map, bg()).unwrap().contains("depth map is empty"));
    }
}
