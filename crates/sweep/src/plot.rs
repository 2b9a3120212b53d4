//! Error-against-time scatter plots as PNG: points coloured by series, the Pareto front drawn
//! through the points no other beats on both axes, log-scaled time. Text is drawn with
//! ab_glyph and the font egui ships, so no system font is needed.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use image::{Rgb, RgbImage};

const WIDTH: u32 = 960;
const HEIGHT: u32 = 640;
const MARGIN: (f64, f64, f64, f64) = (90.0, 30.0, 60.0, 70.0); // left, right, top, bottom
const PALETTE: [[u8; 3]; 8] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
];

/// One measured configuration.
pub struct Point {
    pub series: String,
    pub label: String,
    pub millis: f64,
    pub error: f64,
}

/// Indices of the points on the Pareto front (no other point is both faster and more
/// accurate), fastest first.
pub fn pareto_front(points: &[Point]) -> Vec<usize> {
    let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p.millis, p.error)).collect();
    shadelab_render::math::pareto_front(&pairs)
}

struct Canvas<'f> {
    image: RgbImage,
    font: FontRef<'f>,
}

impl Canvas<'_> {
    fn blend(&mut self, x: i64, y: i64, colour: [u8; 3], alpha: f32) {
        if x < 0 || y < 0 || x >= i64::from(WIDTH) || y >= i64::from(HEIGHT) {
            return;
        }
        let p = self.image.get_pixel_mut(x as u32, y as u32);
        for (channel, target) in p.0.iter_mut().zip(colour) {
            *channel = (f32::from(*channel) * (1.0 - alpha) + f32::from(target) * alpha).round() as u8;
        }
    }

    fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), colour: [u8; 3], width: f64) {
        let steps = ((x1 - x0).abs().max((y1 - y0).abs()) * 2.0).ceil().max(1.0) as usize;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            self.disc(x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, width / 2.0, colour);
        }
    }

    fn disc(&mut self, cx: f64, cy: f64, r: f64, colour: [u8; 3]) {
        let reach = r.ceil() as i64 + 1;
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let (x, y) = (cx.round() as i64 + dx, cy.round() as i64 + dy);
                let d = ((x as f64 - cx).powi(2) + (y as f64 - cy).powi(2)).sqrt();
                let alpha = (r + 0.5 - d).clamp(0.0, 1.0) as f32;
                if alpha > 0.0 {
                    self.blend(x, y, colour, alpha);
                }
            }
        }
    }

    fn text_width(&self, text: &str, size: f32) -> f64 {
        let scaled = self.font.as_scaled(PxScale::from(size));
        text.chars().map(|c| f64::from(scaled.h_advance(self.font.glyph_id(c)))).sum()
    }

    /// Draws `text` with its baseline's left end at (x, y).
    fn text(&mut self, text: &str, x: f64, y: f64, size: f32, colour: [u8; 3]) {
        let font = self.font.clone();
        let scaled = font.as_scaled(PxScale::from(size));
        let mut caret = x as f32;
        for c in text.chars() {
            let id = font.glyph_id(c);
            let glyph = id.with_scale_and_position(size, point(caret, y as f32));
            caret += scaled.h_advance(id);
            if let Some(outline) = font.outline_glyph(glyph) {
                let bounds = outline.px_bounds();
                let mut covered = Vec::new();
                outline.draw(|gx, gy, alpha| covered.push((gx, gy, alpha)));
                for (gx, gy, alpha) in covered {
                    self.blend(bounds.min.x as i64 + i64::from(gx), bounds.min.y as i64 + i64::from(gy), colour, alpha);
                }
            }
        }
    }
}

fn nice_steps(min: f64, max: f64, count: usize) -> Vec<f64> {
    let raw = (max - min) / count as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(raw);
    let first = (min / step).ceil() * step;
    (0..).map(|i| first + i as f64 * step).take_while(|v| *v <= max + step * 1e-9).collect()
}

/// Plots `points` (time in ms on a log axis, error linear from 0) with the Pareto front and
/// its labels, and returns the PNG's pixels.
pub fn error_against_time(title: &str, error_axis: &str, points: &[Point]) -> RgbImage {
    let font = FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).expect("egui's font parses");
    let mut c = Canvas { image: RgbImage::from_pixel(WIDTH, HEIGHT, Rgb([255, 255, 255])), font };
    let (left, right, top, bottom) = MARGIN;
    let (x0, x1, y0, y1) = (left, f64::from(WIDTH) - right, top, f64::from(HEIGHT) - bottom);
    let (tmin, tmax) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.millis), b.max(p.millis)));
    let (lmin, lmax) = ((tmin * 0.8).max(1e-3).log10(), (tmax * 1.25).log10());
    let emax = points.iter().map(|p| p.error).fold(0.0, f64::max).max(1e-9) * 1.1;
    let px = |ms: f64| x0 + (ms.log10() - lmin) / (lmax - lmin) * (x1 - x0);
    let py = |e: f64| y1 - e / emax * (y1 - y0);
    let grey = [200, 200, 200];
    let ink = [40, 40, 40];

    for e in nice_steps(0.0, emax, 6) {
        c.line((x0, py(e)), (x1, py(e)), grey, 1.0);
        let label = format!("{e:.3}");
        let w = c.text_width(&label, 15.0);
        c.text(&label, x0 - w - 8.0, py(e) + 5.0, 15.0, ink);
    }
    let mut decade = 10f64.powf(lmin.floor());
    while decade.log10() <= lmax {
        for m in [1.0, 2.0, 5.0] {
            let ms = decade * m;
            if ms.log10() >= lmin && ms.log10() <= lmax {
                c.line((px(ms), y0), (px(ms), y1), grey, 1.0);
                let label = if ms >= 1.0 { format!("{ms:.0}") } else { format!("{ms}") };
                let w = c.text_width(&label, 15.0);
                c.text(&label, px(ms) - w / 2.0, y1 + 20.0, 15.0, ink);
            }
        }
        decade *= 10.0;
    }
    c.line((x0, y1), (x1, y1), ink, 1.5);
    c.line((x0, y0), (x0, y1), ink, 1.5);
    c.text(title, x0, 35.0, 20.0, ink);
    let axis = "render time per frame (ms, log scale)";
    let w = c.text_width(axis, 16.0);
    c.text(axis, (x0 + x1) / 2.0 - w / 2.0, f64::from(HEIGHT) - 22.0, 16.0, ink);
    c.text(error_axis, 10.0, y0 - 12.0, 16.0, ink);

    let mut series: Vec<&str> = Vec::new();
    for p in points {
        if !series.contains(&p.series.as_str()) {
            series.push(&p.series);
        }
    }
    let colour = |name: &str| PALETTE[series.iter().position(|s| *s == name).unwrap_or(0) % PALETTE.len()];
    let front = pareto_front(points);
    for pair in front.windows(2) {
        let (a, b) = (&points[pair[0]], &points[pair[1]]);
        c.line((px(a.millis), py(a.error)), (px(b.millis), py(b.error)), ink, 2.0);
    }
    for p in points {
        c.disc(px(p.millis), py(p.error), 4.5, colour(&p.series));
    }
    // Labels on the front, skipping one that would overlap the last drawn.
    let mut last: Option<(f64, f64)> = None;
    for &i in &front {
        let p = &points[i];
        let (x, y) = (px(p.millis), py(p.error));
        c.disc(x, y, 2.0, ink);
        if last.is_none_or(|(lx, ly)| (x - lx).abs() > 160.0 || (y - ly).abs() > 16.0) {
            c.text(&p.label, x + 8.0, y - 8.0, 13.0, ink);
            last = Some((x, y));
        }
    }
    for (k, name) in series.iter().enumerate() {
        let y = y0 + 20.0 + k as f64 * 22.0;
        c.disc(x1 - 170.0, y - 5.0, 5.0, colour(name));
        c.text(name, x1 - 158.0, y, 15.0, ink);
    }
    let y = y0 + 20.0 + series.len() as f64 * 22.0;
    c.line((x1 - 178.0, y - 5.0), (x1 - 162.0, y - 5.0), ink, 2.0);
    c.text("Pareto front", x1 - 158.0, y, 15.0, ink);
    c.image
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(millis: f64, error: f64) -> Point {
        Point { series: "s".into(), label: String::new(), millis, error }
    }

    #[test]
    fn the_front_keeps_only_points_nothing_beats_on_both_axes() {
        let points = [p(1.0, 0.5), p(2.0, 0.6), p(2.0, 0.3), p(4.0, 0.1), p(5.0, 0.1), p(3.0, 0.4)];
        assert_eq!(pareto_front(&points), [0, 2, 3]);
    }

    #[test]
    fn a_plot_has_ink_where_the_points_are() {
        let image = error_against_time("t", "e", &[p(1.0, 0.5), p(10.0, 0.1)]);
        assert_eq!(image.dimensions(), (WIDTH, HEIGHT));
        let inked = image.pixels().filter(|px| px.0 != [255, 255, 255]).count();
        assert!(inked > 5_000, "axes, grid, text and points: {inked}");
    }
}
