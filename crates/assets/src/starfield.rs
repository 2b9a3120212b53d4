//! The environment-mapping lab's sky: a cube map in which a reflection shows shape and
//! orientation.
//!
//! Above the horizon, space: a navy sky with nebula clouds (magenta and cyan fractal noise),
//! a band of stars, thousands of small white and blue stars, a bright star with a wide glow on
//! the +Z face, a ringed planet and a pale moon. At the horizon, a glow whose hue turns with
//! the compass (gold towards +Z, rose towards +X, teal towards -Z, green towards -X). Below
//! it, a dark planet surface ruled with a grid that recedes to the horizon. A mirrored ship
//! shows which way is up and which way it faces. Every texel is a function of its direction
//! only (noise over the unit sphere, stars splatted by angular distance), so the six faces
//! meet without seams.

use crate::cube;
use glam::Vec3;
use shadelab_rng::Rng;

/// Texels per face side: the knee of the cube-map sweep (error against memory), see
/// docs/sweeps.md.
pub const FACE_SIZE: u32 = 1024;

struct Star {
    dir: Vec3,
    colour: Vec3,
    /// Gaussian radius, radians.
    sigma: f32,
}

const NAVY: Vec3 = Vec3::new(0.015, 0.025, 0.075);
const BAND_GLOW: Vec3 = Vec3::new(0.05, 0.055, 0.09);
const BRIGHT_STAR: Vec3 = Vec3::new(0.35, 0.25, 1.0);
/// The ringed planet's direction, its angular radius (radians) and its ring's tilt.
const PLANET: Vec3 = Vec3::new(-0.62, 0.38, 0.68);
const PLANET_RADIUS: f32 = 0.13;
/// The moon's direction and angular radius.
const MOON: Vec3 = Vec3::new(0.72, 0.45, -0.52);
const MOON_RADIUS: f32 = 0.07;

/// The horizon's hue towards a compass direction: gold +Z, rose +X, teal -Z, green -X.
fn horizon_hue(d: Vec3) -> Vec3 {
    let flat = Vec3::new(d.x, 0.0, d.z).normalize_or(Vec3::Z);
    let weight = |axis: Vec3| flat.dot(axis).max(0.0).powi(2);
    Vec3::new(1.0, 0.7, 0.3) * weight(Vec3::Z)
        + Vec3::new(0.95, 0.35, 0.55) * weight(Vec3::X)
        + Vec3::new(0.2, 0.7, 0.85) * weight(-Vec3::Z)
        + Vec3::new(0.45, 0.85, 0.3) * weight(-Vec3::X)
}

fn hash(x: i32, y: i32, z: i32, seed: u32) -> f32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ (z as u32).wrapping_mul(0xcb1a_b31f);
    h ^= seed.wrapping_mul(0x9e37_79b9);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2c1b_3c6d);
    h ^= h >> 12;
    h = h.wrapping_mul(0x297a_2d39);
    h ^= h >> 15;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Value noise in [0, 1], smooth (quintic) between lattice points.
fn noise(p: Vec3, seed: u32) -> f32 {
    let base = p.floor();
    let f = p - base;
    let fade = f * f * f * (f * (f * 6.0 - Vec3::splat(15.0)) + Vec3::splat(10.0));
    let (x, y, z) = (base.x as i32, base.y as i32, base.z as i32);
    let at = |dx, dy, dz| hash(x + dx, y + dy, z + dz, seed);
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let x00 = lerp(at(0, 0, 0), at(1, 0, 0), fade.x);
    let x10 = lerp(at(0, 1, 0), at(1, 1, 0), fade.x);
    let x01 = lerp(at(0, 0, 1), at(1, 0, 1), fade.x);
    let x11 = lerp(at(0, 1, 1), at(1, 1, 1), fade.x);
    lerp(lerp(x00, x10, fade.y), lerp(x01, x11, fade.y), fade.z)
}

/// Fractal noise: five octaves, each twice as fine and half as strong.
fn clouds(p: Vec3, seed: u32) -> f32 {
    let (mut sum, mut amplitude, mut scale) = (0.0, 0.5, 1.0);
    for octave in 0..5 {
        sum += amplitude * noise(p * scale, seed + octave);
        amplitude *= 0.5;
        scale *= 2.03;
    }
    sum / 0.96875
}

fn smoothstep(lo: f32, hi: f32, x: f32) -> f32 {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The sky and ground along `d` (unit length), before the stars.
fn backdrop(d: Vec3) -> Vec3 {
    let hue = horizon_hue(d);
    let above = smoothstep(-0.01, 0.01, d.y);
    let glow = hue * (0.55 * (-(d.y / 0.05).powi(2)).exp() + 0.18 * (-(d.y / 0.25).powi(2)).exp());
    // Space: navy, the band's faint glow, nebula clouds where the noise runs high.
    let nebula = smoothstep(0.42, 0.75, clouds(d * 2.6, 11));
    let tint = Vec3::new(0.6, 0.15, 0.5).lerp(Vec3::new(0.1, 0.5, 0.7), clouds(d * 4.0 + Vec3::splat(7.0), 23));
    // The compass hue reaches up the sky too, fading towards the zenith.
    let dusk = hue * 0.14 * (1.0 - d.y.max(0.0)).powi(2);
    let mut sky = NAVY + dusk + BAND_GLOW * (-(d.y / 0.2).powi(2)).exp() + tint * nebula * 0.7;
    sky += landmarks(d);
    // Ground: a plane one unit below, ruled every unit, the lines fading into the distance.
    let ground = if d.y < 0.0 {
        let p = Vec3::new(d.x, 0.0, d.z) / -d.y;
        let distance = p.length();
        let line = |c: f32| {
            let off = (c - c.round()).abs();
            (-(off / (0.03 + 0.004 * distance)).powi(2)).exp()
        };
        let grid = line(p.x).max(line(p.z)) * (-distance / 18.0).exp();
        Vec3::new(0.05, 0.055, 0.07) + hue * 0.06 + Vec3::new(0.35, 0.45, 0.55) * grid
    } else {
        Vec3::ZERO
    };
    ground.lerp(sky, above) + glow
}

/// The ringed planet and the moon: discs shaded from one side.
fn landmarks(d: Vec3) -> Vec3 {
    let mut colour = Vec3::ZERO;
    let disc = |centre: Vec3, radius: f32| {
        let centre = centre.normalize();
        let angle = d.dot(centre).clamp(-1.0, 1.0).acos();
        (angle < radius).then(|| {
            // Where on the disc, from -1 to 1 across it, lit from the +Y side.
            let side = Vec3::Y.reject_from(centre).normalize_or(Vec3::X);
            let across = (d - centre * d.dot(centre)) / radius.sin();
            (across.dot(side), 1.0 - (angle / radius).powi(2))
        })
    };
    if let Some((up, inside)) = disc(PLANET, PLANET_RADIUS) {
        let bands = 0.5 + 0.5 * (up * 14.0).sin();
        let lit = smoothstep(-0.6, 0.8, up) * inside.sqrt();
        colour += Vec3::new(0.8, 0.55, 0.3).lerp(Vec3::new(0.95, 0.85, 0.6), bands) * lit * 0.9;
    }
    // The ring: a thin tilted ellipse around the planet, in front of the sky.
    let centre = PLANET.normalize();
    let east = Vec3::Y.cross(centre).normalize();
    let north = centre.cross(east);
    let local = Vec3::new(d.dot(east), d.dot(north) * 3.2, 0.0) / PLANET_RADIUS.sin();
    let r = local.length();
    if d.dot(centre) > 0.0 && (1.35..1.75).contains(&r) {
        colour += Vec3::new(0.7, 0.65, 0.55) * 0.6 * (1.0 - ((r - 1.55) / 0.2).abs());
    }
    if let Some((up, inside)) = disc(MOON, MOON_RADIUS) {
        let craters = smoothstep(0.55, 0.75, clouds(d * 40.0, 41));
        let lit = smoothstep(-0.9, 0.4, up) * inside.sqrt();
        colour += Vec3::new(0.85, 0.88, 0.9) * (1.0 - 0.35 * craters) * lit;
    }
    colour
}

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
    // The ground hides what is below the horizon, and the planets what is behind them.
    let behind = |dir: Vec3, centre: Vec3, radius: f32| dir.dot(centre.normalize()) > radius.cos();
    stars.retain(|s| s.dir.y > 0.0 && !behind(s.dir, PLANET, PLANET_RADIUS) && !behind(s.dir, MOON, MOON_RADIUS));
    stars
}

/// The six faces, in WebGPU order (+X, -X, +Y, -Y, +Z, -Z).
pub fn faces(size: u32) -> Vec<image::RgbImage> {
    let n = size as usize;
    let texel = |i: usize| 2.0 * (i as f32 + 0.5) / size as f32 - 1.0;
    let mut light: Vec<Vec<Vec3>> = (0..6)
        .map(|face| {
            (0..n * n).map(|i| backdrop(cube::direction(face, texel(i % n), texel(i / n)).normalize())).collect()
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

    /// What a reflection needs to show orientation: up is not down (stars above, a ruled
    /// ground below), each compass direction has its own horizon hue, and the landmarks are
    /// where they are declared, the bright star on +Z.
    #[test]
    fn up_down_and_every_compass_direction_look_different() {
        let faces = faces(128);
        let stars = |img: &image::RgbImage| img.pixels().filter(|p| luminance(p) > 0.3).count();
        assert!(stars(&faces[2]) > 50, "+Y has stars");
        assert!(faces[3].pixels().all(|p| luminance(p) < 0.75), "-Y is ground, no stars");
        let grid = faces[3].pixels().filter(|p| luminance(p) > 0.25).count();
        assert!(grid > 128 * 128 / 50, "the ground is ruled ({grid} bright texels)");
        // Just below the horizon, in the middle of each side face: four distinct hues.
        let horizon: Vec<Vec3> = [0, 1, 4, 5]
            .map(|face| {
                let p = faces[face].get_pixel(64, 66).0;
                Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0
            })
            .to_vec();
        for (i, a) in horizon.iter().enumerate() {
            for b in &horizon[i + 1..] {
                assert!((*a - *b).length() > 0.08, "horizon hues {a} and {b} are too alike");
            }
        }
        let brightest = |face: usize| faces[face].pixels().map(luminance).fold(0.0, f32::max);
        assert!(brightest(4) > 0.95, "the bright star");
        assert_eq!(cube::face_coords(BRIGHT_STAR).0, 4);
        for (landmark, colour) in [(PLANET, Vec3::new(0.8, 0.55, 0.3)), (MOON, Vec3::new(0.85, 0.88, 0.9))] {
            let lit = backdrop((landmark.normalize() + Vec3::Y * 0.02).normalize());
            assert!(lit.dot(colour) > 0.2, "a landmark at {landmark}: {lit}");
        }
    }
}
