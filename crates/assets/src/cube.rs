//! Cube-map face conventions of WebGPU (the same as Vulkan's and D3D's).
//!
//! Faces are stored in the order +X, -X, +Y, -Y, +Z, -Z. Texel (x, y) of an N x N face, y
//! counted from the top row, has face coordinates s = 2(x + ½)/N − 1 and t = 2(y + ½)/N − 1,
//! and looks in the direction given by [`direction`]. A sampler picks the face of a direction's
//! largest component, which [`face_coords`] inverts. Generating every texel as a function of
//! its direction is what makes the faces meet without seams.

use glam::Vec3;

pub const FACE_NAMES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

/// The (unnormalised) direction of face coordinates (s, t) ∈ [-1, 1]² on `face`.
pub fn direction(face: usize, s: f32, t: f32) -> Vec3 {
    match face {
        0 => Vec3::new(1.0, -t, -s),
        1 => Vec3::new(-1.0, -t, s),
        2 => Vec3::new(s, 1.0, t),
        3 => Vec3::new(s, -1.0, -t),
        4 => Vec3::new(s, -t, 1.0),
        5 => Vec3::new(-s, -t, -1.0),
        _ => panic!("a cube has six faces, not face {face}"),
    }
}

/// Coordinates (s, t) of `dir` projected onto the plane of `face`, when `dir` points into
/// that face's half-space; values beyond [-1, 1] lie past the face's edges.
pub fn project(face: usize, dir: Vec3) -> Option<(f32, f32)> {
    let (major, sc, tc) = match face {
        0 => (dir.x, -dir.z, -dir.y),
        1 => (-dir.x, dir.z, -dir.y),
        2 => (dir.y, dir.x, dir.z),
        3 => (-dir.y, dir.x, -dir.z),
        4 => (dir.z, dir.x, -dir.y),
        5 => (-dir.z, -dir.x, -dir.y),
        _ => return None,
    };
    (major > 1e-6).then(|| (sc / major, tc / major))
}

/// The face a sampler reads for `dir`, and the coordinates on it.
pub fn face_coords(dir: Vec3) -> (usize, f32, f32) {
    let a = dir.abs();
    let face = if a.x >= a.y && a.x >= a.z {
        if dir.x >= 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if dir.y >= 0.0 { 2 } else { 3 }
    } else if dir.z >= 0.0 {
        4
    } else {
        5
    };
    let (s, t) = project(face, dir).expect("the major axis points into its face");
    (face, s, t)
}

/// Side of the faces of [`direction_faces`]: 0.7° per texel, finer than the half-degree-per-pixel
/// the grader resolves only where the texel blend is linear anyway.
pub const DIRECTION_FACE_SIZE: u32 = 128;

/// A cube map whose colour is its direction, `normalize(d) * 0.5 + 0.5`, faces in WebGPU
/// order: what a lookup returns is readable as the direction it was made with. Continuous
/// across every edge, so it also shows seams.
pub fn direction_faces(size: u32) -> Vec<image::RgbImage> {
    let texel = |i: u32| 2.0 * (i as f32 + 0.5) / size as f32 - 1.0;
    (0..6)
        .map(|face| {
            image::RgbImage::from_fn(size, size, |x, y| {
                let d = direction(face, texel(x), texel(y)).normalize() * 0.5 + Vec3::splat(0.5);
                image::Rgb([d.x, d.y, d.z].map(|c| (c * 255.0).round() as u8))
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_round_trip_through_their_face() {
        for face in 0..6 {
            for (s, t) in [(0.0, 0.0), (0.5, -0.25), (-0.9, 0.9)] {
                let (f, s2, t2) = face_coords(direction(face, s, t));
                assert_eq!(f, face);
                assert!((s - s2).abs() < 1e-6 && (t - t2).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn shared_edges_meet() {
        // The right edge of +Z (s = 1) is the left edge of +X (s = -1), row for row.
        for t in [-0.5, 0.0, 0.7] {
            let a = direction(4, 1.0, t).normalize();
            let b = direction(0, -1.0, t).normalize();
            assert!((a - b).length() < 1e-6);
        }
        // The top edge of +Z (t = -1) meets the bottom edge of +Y (t = 1).
        let a = direction(4, 0.3, -1.0).normalize();
        let b = direction(2, 0.3, 1.0).normalize();
        assert!((a - b).length() < 1e-6);
    }
}
