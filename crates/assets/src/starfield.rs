//! The environment-mapping lab's sky: a star-field cube map.
//!
//! Navy background, a faint glow and a dense band of stars around the horizon, thousands of
//! small white and blue stars elsewhere, and one bright star with a wide glow on the +Z face.
//! Every texel is a function of its direction only (stars are splatted by angular distance),
//! so the six faces meet without seams.

use crate::cube;
use glam::Vec3;
use shadelab_rng::Rng;

pub const FACE_SIZE: u32 = 512;

struct Star {
    dir: Vec3,
    colour: Vec3,
    /// Gaussian radius, radians.
    sigma: f32,
}

const NAVY: Vec3 = Vec3::new(0.015, 0.025, 0.075);
const BAND_GLOW: Vec3 = Vec3::new(0.05, 0.055, 0.09);
const BRIGHT_STAR: Vec3 = Vec3::new(0.35, 0.25, 1.0);

fn stars() -> Vec<Star> {
    let mut rng = Rng::new(0x5ad_e1ab);
    let mut stars = Vec::new();
    let star = |rng: &mut Rng, dir: Vec3| {
        let brightness = 0.3 + 0.7 * rng.next_f32().powi(5);
        let blue = rng.next_f32();
        let tint = Vec3::ONE.lerp(Vec3::new(0.55, 0.7, 1.0), blue * blue);
        Star { dir: dir.normalize(), colour: tint * brightness * 1.6, sigma: 0.0011 + 0.0016 * brightness }
    };
    for _ in 0..4_000 {
        let dir = Vec3::new(rng.normal(), rng.normal(), rng.normal());
        stars.push(star(&mut rng, dir));
    }
    // The band: heights from a narrow normal distribution, all around the horizon.
    for _ in 0..14_000 {
        let y = (0.1 * rng.normal()).clamp(-0.99, 0.99);
        let phi = std::f32::consts::TAU * rng.next_f32();
        let r = (1.0 - y * y).sqrt();
        stars.push(star(&mut rng, Vec3::new(r * phi.cos(), y, r * phi.sin())));
    }
    let bright = BRIGHT_STAR.normalize();
    stars.push(Star { dir: bright, colour: Vec3::new(2.5, 2.5, 2.8), sigma: 0.004 });
    stars.push(Star { dir: bright, colour: Vec3::new(0.25, 0.3, 0.5), sigma: 0.06 });
    stars
}

/// The six faces, in WebGPU order (+X, -X, +Y, -Y, +Z, -Z).
pub fn faces(size: u32) -> Vec<image::RgbImage> {
    let n = size as usize;
    let texel = |i: usize| 2.0 * (i as f32 + 0.5) / size as f32 - 1.0;
    let mut light: Vec<Vec<Vec3>> = (0..6)
        .map(|face| {
            (0..n * n)
                .map(|i| {
                    let dir = cube::direction(face, texel(i % n), texel(i / n)).normalize();
                    NAVY + BAND_GLOW * (-(dir.y / 0.2).powi(2)).exp()
                })
                .collect()
        })
        .collect();

    for star in stars() {
        let reach = 4.0 * star.sigma;
        for (face, texels) in light.iter_mut().enumerate() {
            let Some((s, t)) = cube::project(face, star.dir) else { continue };
            // Angular size of a texel here (smaller towards the corners).
            let texel_angle = 2.0 / size as f32 / (1.0 + s * s + t * t);
            let radius = reach / texel_angle;
            let reach_st = radius * 2.0 / size as f32;
            if s.abs() > 1.0 + reach_st || t.abs() > 1.0 + reach_st {
                continue;
            }
            let to_index = |c: f32| (c + 1.0) * 0.5 * size as f32;
            let (cx, cy) = (to_index(s), to_index(t));
            let range = |c: f32| {
                let lo = (c - radius - 1.0).floor().max(0.0) as usize;
                let hi = ((c + radius + 1.0).ceil().max(0.0) as usize).min(n);
                lo..hi
            };
            for y in range(cy) {
                for x in range(cx) {
                    let dir = cube::direction(face, texel(x), texel(y)).normalize();
                    let d = (dir - star.dir).length();
                    if d < reach {
                        texels[y * n + x] += star.colour * (-0.5 * (d / star.sigma).powi(2)).exp();
                    }
                }
            }
        }
    }

    light
        .into_iter()
        .map(|texels| {
            image::RgbImage::from_fn(size, size, |x, y| {
                let c = texels[(y * size + x) as usize];
                image::Rgb(c.to_array().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8))
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn luminance(p: &image::Rgb<u8>) -> f32 {
        p.0.iter().map(|&c| c as f32).sum::<f32>() / (3.0 * 255.0)
    }

    /// Along every one of the cube's twelve edges (each seen from both faces), a border texel
    /// differs from the texel across the edge about as much as neighbouring texels differ on
    /// either side of it: the sum of differences across the edge is at most 2.5 times the mean
    /// of the two faces' sums one texel in, plus a little for the empty poles (measured: at
    /// most 1.9 times, where both sums are under 1).
    #[test]
    fn faces_meet_without_seams_along_all_twelve_edges() {
        let size = 128;
        let faces = faces(size);
        let at = |face: usize, (x, y): (u32, u32)| luminance(faces[face].get_pixel(x, y));
        let coord = |i: f32| 2.0 * (i + 0.5) / size as f32 - 1.0;
        let texel = |c: f32| (((c + 1.0) * 0.5 * size as f32) - 0.5).round().clamp(0.0, size as f32 - 1.0) as u32;
        let across = |face: usize, s: f32, t: f32| {
            let (other, s2, t2) = cube::face_coords(cube::direction(face, s, t));
            assert_ne!(other, face, "past the edge is another face");
            (other, (texel(s2), texel(t2)))
        };
        let last = size - 1;
        let mut worst: f32 = 0.0;
        let mut sides = 0;
        for face in 0..6 {
            // Per side: the border texel, its inward neighbour, and points a half and one and a
            // half texels past the edge (the border texel across it and that one's neighbour).
            let side = |k: usize, i: u32| {
                let (n, f) = (i as f32, size as f32);
                match k {
                    0 => ((0, i), (1, i), [-1.0, -2.0].map(|p| (coord(p), coord(n)))),
                    1 => ((last, i), (last - 1, i), [0.0, 1.0].map(|p| (coord(f + p), coord(n)))),
                    2 => ((i, 0), (i, 1), [-1.0, -2.0].map(|p| (coord(n), coord(p)))),
                    _ => ((i, last), (i, last - 1), [0.0, 1.0].map(|p| (coord(n), coord(f + p)))),
                }
            };
            for k in 0..4 {
                let (mut seam, mut here, mut there) = (0.0, 0.0, 0.0);
                for i in 2..last - 1 {
                    let (border, inner, [(s1, t1), (s2, t2)]) = side(k, i);
                    let (other, across_border) = across(face, s1, t1);
                    let (other2, across_inner) = across(face, s2, t2);
                    assert_eq!(other, other2);
                    seam += (at(face, border) - at(other, across_border)).abs();
                    here += (at(face, border) - at(face, inner)).abs();
                    there += (at(other, across_border) - at(other, across_inner)).abs();
                }
                let inside = (here + there) / 2.0;
                println!("face {face}: seam {seam:.2}, one texel in {here:.2} and {there:.2}");
                worst = worst.max(seam / inside.max(1e-3));
                assert!(seam <= 2.5 * inside + 0.25, "face {face}: seam {seam} against {here} and {there} inside");
                sides += 1;
            }
        }
        println!("largest seam / inside: {worst:.2}");
        assert_eq!(sides, 24, "12 edges, each from both of its faces");
    }

    #[test]
    fn band_is_denser_than_the_poles_and_the_bright_star_is_on_pz() {
        let faces = faces(128);
        let stars = |img: &image::RgbImage| img.pixels().filter(|p| luminance(p) > 0.3).count();
        assert!(stars(&faces[4]) > 3 * stars(&faces[2]), "side faces hold the band, +Y does not");
        assert!(stars(&faces[2]) > 50, "but +Y has stars too");
        let max_face = (0..6).max_by(|&a, &b| {
            let m = |f: usize| faces[f].pixels().map(luminance).fold(0.0, f32::max);
            m(a).total_cmp(&m(b)).then((a == 4).cmp(&(b == 4)))
        });
        assert_eq!(max_face, Some(4));
        let (face, ..) = cube::face_coords(BRIGHT_STAR);
        assert_eq!(face, 4);
    }
}
