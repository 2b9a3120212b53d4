//! Image comparison: FLIP (NVIDIA's perceptual difference, as wgpu's own image tests use it),
//! the share of pixels that differ visibly, and, for the shadow tasks, where the shadow differs.

use crate::manifest::Threshold;
use serde::{Deserialize, Serialize};

/// FLIP's viewing condition: a 0.7 m away 24" 1080p monitor, FLIP's default.
const PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Scores {
    pub flip_mean: f32,
    pub flip_p95: f32,
    /// Share of pixels whose FLIP error exceeds the task's per-pixel threshold.
    pub differing_fraction: f32,
    pub passed: bool,
}

pub struct Comparison {
    pub scores: Scores,
    /// FLIP error per pixel, magma-coloured (black = same, yellow = very different).
    pub heat_map: image::RgbImage,
    /// Per-pixel FLIP values.
    pub errors: Vec<f32>,
}

/// Channel differences up to this many 8-bit steps count as none. Renders are made in float
/// and rounded to 8 bits for comparison, so backends whose float results differ in the last
/// bits land one step apart at rounding boundaries; FLIP is sensitive enough in dark colours
/// that a whole image one step off scores a mean of 0.026 (an environment shown through a
/// constant direction, Vulkan lavapipe against GL llvmpipe).
const ROUNDING_STEPS: u8 = 1;

fn rgb8(image: &image::RgbaImage) -> nv_flip::FlipImageRgb8 {
    let rgb: Vec<u8> = image.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    nv_flip::FlipImageRgb8::with_data(image.width(), image.height(), &rgb)
}

/// `test` with every channel within [`ROUNDING_STEPS`] of `reference` set to the reference's.
fn without_rounding(reference: &image::RgbaImage, test: &image::RgbaImage) -> image::RgbaImage {
    let mut snapped = test.clone();
    for (t, r) in snapped.pixels_mut().zip(reference.pixels()) {
        for (tc, rc) in t.0.iter_mut().zip(r.0) {
            if tc.abs_diff(rc) <= ROUNDING_STEPS {
                *tc = rc;
            }
        }
    }
    snapped
}

/// Compares `test` with `reference` (same size) under `threshold`.
pub fn compare(reference: &image::RgbaImage, test: &image::RgbaImage, threshold: &Threshold) -> Comparison {
    assert_eq!(reference.dimensions(), test.dimensions(), "compared images differ in size");
    let test = without_rounding(reference, test);
    let error_map = nv_flip::flip(rgb8(reference), rgb8(&test), PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&error_map);
    let errors = error_map.to_vec();
    let differing = errors.iter().filter(|&&e| e > threshold.pixel_flip).count();
    let differing_fraction = differing as f32 / errors.len().max(1) as f32;
    let flip_mean = pool.mean();
    let flip_p95 = pool.get_percentile(0.95, false);
    let passed = flip_mean <= threshold.flip_mean && differing_fraction <= threshold.pixel_fraction;
    let heat = error_map.apply_color_lut(&nv_flip::magma_lut());
    let heat_map = image::RgbImage::from_raw(heat.width(), heat.height(), heat.to_vec())
        .expect("FLIP returns RGB8 of the input size");
    Comparison { scores: Scores { flip_mean, flip_p95, differing_fraction, passed }, heat_map, errors }
}

/// How the shadow differs, from two shadow-term images (white lit, black shadowed, the clear
/// colour elsewhere): what a student can act on.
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
    /// `ignore`: colours that are neither lit nor shadowed (the clear colour, the view's
    /// "don't care" colour for surfaces facing away from the light).
    pub fn new(reference: &image::RgbaImage, test: &image::RgbaImage, ignore: &[[u8; 3]]) -> Self {
        let (mut shadow, mut lit, mut missing, mut extra) = (0usize, 0usize, 0usize, 0usize);
        for (r, t) in reference.pixels().zip(test.pixels()) {
            if ignore.contains(&[r[0], r[1], r[2]]) {
                continue;
            }
            let in_shadow = |p: &image::Rgba<u8>| p[0] < 128;
            if in_shadow(r) {
                shadow += 1;
                missing += usize::from(!in_shadow(t));
            } else {
                lit += 1;
                extra += usize::from(in_shadow(t));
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

/// Where the visible differences are: their share and bounding box, in words.
pub fn describe_difference(errors: &[f32], width: u32, threshold: f32) -> Option<String> {
    let mut bounds: Option<(u32, u32, u32, u32)> = None;
    let mut count = 0;
    for (i, &e) in errors.iter().enumerate() {
        if e > threshold {
            count += 1;
            let (x, y) = (i as u32 % width, i as u32 / width);
            bounds = Some(match bounds {
                None => (x, y, x, y),
                Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
            });
        }
    }
    let (x0, y0, x1, y1) = bounds?;
    let share = 100.0 * count as f32 / errors.len() as f32;
    Some(format!("{share:.1}% of pixels differ visibly, within x {x0}..{x1}, y {y0}..{y1}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_pass_and_inverted_fail() {
        let a = image::RgbaImage::from_fn(32, 32, |x, y| image::Rgba([(x * 8) as u8, (y * 8) as u8, 100, 255]));
        let threshold = Threshold { flip_mean: 0.01, pixel_flip: 0.3, pixel_fraction: 0.002 };
        let same = compare(&a, &a, &threshold);
        assert!(same.scores.passed && same.scores.flip_mean == 0.0);
        let inverted = image::RgbaImage::from_fn(32, 32, |x, y| {
            let p = a.get_pixel(x, y);
            image::Rgba([255 - p[0], 255 - p[1], 255 - p[2], 255])
        });
        let c = compare(&a, &inverted, &threshold);
        assert!(!c.scores.passed && c.scores.differing_fraction > 0.5);
    }

    #[test]
    fn one_rounding_step_is_no_difference_and_two_are() {
        let dark = image::RgbaImage::from_pixel(64, 64, image::Rgba([42, 47, 69, 255]));
        let threshold = Threshold { flip_mean: 0.01, pixel_flip: 0.3, pixel_fraction: 0.002 };
        let one_up = image::RgbaImage::from_pixel(64, 64, image::Rgba([43, 47, 70, 255]));
        assert_eq!(compare(&dark, &one_up, &threshold).scores.flip_mean, 0.0);
        let two_up = image::RgbaImage::from_pixel(64, 64, image::Rgba([44, 49, 71, 255]));
        let c = compare(&dark, &two_up, &threshold);
        assert!(c.scores.flip_mean > 0.0, "{:?}", c.scores);
    }

    #[test]
    fn shadow_regions_count_both_ways() {
        let clear = [230, 230, 230];
        let reference =
            image::RgbaImage::from_fn(4, 1, |x, _| image::Rgba(if x < 2 { [0, 0, 0, 255] } else { [255; 4] }));
        let test = image::RgbaImage::from_fn(4, 1, |x, _| {
            image::Rgba(if x == 0 || x == 3 { [0, 0, 0, 255] } else { [255; 4] })
        });
        let r = ShadowRegions::new(&reference, &test, &[clear]);
        assert_eq!(r.reference_shadow, 2);
        assert_eq!((r.missing_shadow, r.false_shadow), (0.5, 0.5));
        assert!(r.describe().unwrap().contains("50% of the reference's shadow pixels are lit"));
    }
}
