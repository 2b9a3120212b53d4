//! Primitive shapes. Every round shape is a surface of revolution (a "lathe") of a profile
//! curve, so spheres, ellipsoids and tapered limbs share one tessellation and one normal rule.

use crate::mesh::Mesh;
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_PI_2, PI, TAU};

/// Revolves `profile` — points `(radius, height)` from bottom to top — about the +y axis.
///
/// Normals come from the profile's tangent, so they are smooth along the surface; rings with
/// radius 0 (poles) produce no zero-area triangles.
pub fn lathe(profile: &[Vec2], segments: u32) -> Mesh {
    assert!(profile.len() >= 2 && segments >= 3);
    let mut mesh = Mesh::default();
    let last = profile.len() - 1;
    for (i, p) in profile.iter().enumerate() {
        let tangent = profile[(i + 1).min(last)] - profile[i.saturating_sub(1)];
        // Outward normal in the (radius, height) plane: the tangent turned clockwise.
        let n2 = Vec2::new(tangent.y, -tangent.x).normalize_or_zero();
        for s in 0..=segments {
            let theta = s as f32 / segments as f32 * TAU;
            let (sin, cos) = theta.sin_cos();
            mesh.positions.push(Vec3::new(p.x * cos, p.y, p.x * sin));
            mesh.normals.push(Vec3::new(n2.x * cos, n2.y, n2.x * sin));
            mesh.uvs.push(Vec2::new(s as f32 / segments as f32, 1.0 - i as f32 / last as f32));
        }
    }
    let row = segments + 1;
    for i in 0..last as u32 {
        for s in 0..segments {
            let a = i * row + s;
            let b = a + 1;
            let c = a + row;
            let d = c + 1;
            push_outward(&mut mesh, [a, c, b]);
            push_outward(&mut mesh, [b, c, d]);
        }
    }
    mesh
}

/// Adds a triangle wound counter-clockwise as seen from the side its vertex normals face;
/// zero-area triangles (at poles) are dropped.
fn push_outward(mesh: &mut Mesh, [a, b, c]: [u32; 3]) {
    let p = |i: u32| mesh.positions[i as usize];
    let face = (p(b) - p(a)).cross(p(c) - p(a));
    if face.length_squared() <= f32::EPSILON * f32::EPSILON {
        return;
    }
    let n = |i: u32| mesh.normals[i as usize];
    if face.dot(n(a) + n(b) + n(c)) >= 0.0 {
        mesh.indices.extend([a, b, c]);
    } else {
        mesh.indices.extend([a, c, b]);
    }
}

/// A unit sphere centred at the origin.
pub fn uv_sphere(segments: u32, rings: u32) -> Mesh {
    let profile: Vec<Vec2> = (0..=rings)
        .map(|i| {
            let phi = -FRAC_PI_2 + PI * i as f32 / rings as f32;
            Vec2::new(phi.cos().max(0.0), phi.sin())
        })
        .collect();
    lathe(&profile, segments)
}

/// A capsule along +y from the origin to `(0, length, 0)` whose radius tapers from
/// `bottom_radius` to `top_radius`: the shape of a limb.
pub fn tapered_capsule(length: f32, bottom_radius: f32, top_radius: f32, segments: u32, cap_rings: u32) -> Mesh {
    let cap = |radius: f32, centre: f32, from: f32| {
        (0..=cap_rings).map(move |i| {
            let phi = from + FRAC_PI_2 * i as f32 / cap_rings as f32;
            Vec2::new(radius * phi.cos().max(0.0), centre + radius * phi.sin())
        })
    };
    let profile: Vec<Vec2> = cap(bottom_radius, 0.0, -FRAC_PI_2).chain(cap(top_radius, length, 0.0)).collect();
    lathe(&profile, segments)
}

/// A flat square grid in the xz plane, `[-0.5, 0.5]²` at y = 0, facing +y, uv from 0 to 1.
pub fn plane(cells: u32) -> Mesh {
    let mut mesh = Mesh::default();
    for j in 0..=cells {
        for i in 0..=cells {
            let u = i as f32 / cells as f32;
            let v = j as f32 / cells as f32;
            mesh.positions.push(Vec3::new(u - 0.5, 0.0, v - 0.5));
            mesh.normals.push(Vec3::Y);
            mesh.uvs.push(Vec2::new(u, v));
        }
    }
    let row = cells + 1;
    for j in 0..cells {
        for i in 0..cells {
            let a = j * row + i;
            push_outward(&mut mesh, [a, a + 1, a + row]);
            push_outward(&mut mesh, [a + 1, a + row + 1, a + row]);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle must face the way its vertex normals do, or back-face culling and
    /// lighting disagree.
    fn assert_consistent(mesh: &Mesh) {
        for tri in mesh.indices.chunks_exact(3) {
            let p = |k: usize| mesh.positions[tri[k] as usize];
            let face = (p(1) - p(0)).cross(p(2) - p(0));
            assert!(face.length() > 0.0, "zero-area triangle");
            let normal_sum: Vec3 = (0..3).map(|k| mesh.normals[tri[k] as usize]).sum();
            assert!(face.dot(normal_sum) > 0.0, "triangle wound against its normals");
        }
    }

    #[test]
    fn sphere_is_closed_unit_and_outward() {
        let sphere = uv_sphere(24, 16);
        assert_consistent(&sphere);
        for (p, n) in sphere.positions.iter().zip(&sphere.normals) {
            assert!((p.length() - 1.0).abs() < 1e-5);
            assert!(p.dot(*n) > 0.99, "normal of a unit sphere is its position");
        }
    }

    #[test]
    fn capsule_spans_its_length_plus_caps() {
        let capsule = tapered_capsule(2.0, 0.3, 0.1, 16, 6);
        assert_consistent(&capsule);
        let (lo, hi) = capsule.bounds();
        assert!((lo.y + 0.3).abs() < 1e-5 && (hi.y - 2.1).abs() < 1e-5);
        assert!((hi.x - 0.3).abs() < 1e-3);
    }

    #[test]
    fn plane_faces_up() {
        let plane = plane(3);
        assert_consistent(&plane);
        assert_eq!(plane.triangle_count(), 18);
    }
}
