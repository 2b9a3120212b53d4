//! The humanoid shadow caster of the shadow-mapping lab.
//!
//! A figure built from ellipsoids and tapered limbs: arms held slightly away from the body and
//! legs apart, so the silhouette in the shadow reads as a person (head, arms, legs with a gap
//! between them) from every light direction. Model space: feet on y = 0, 3.9 units tall,
//! facing -z (towards the lab's camera).

use crate::mesh::Mesh;
use crate::shapes::{tapered_capsule, uv_sphere};
use glam::{Mat4, Quat, Vec3};

/// Total height of the figure, as the lab specifies.
pub const HEIGHT: f32 = 3.9;

const SEGMENTS: u32 = 24;

pub fn humanoid() -> Mesh {
    let sphere = uv_sphere(SEGMENTS, 12);
    let mut body = Mesh::default();
    let mut ellipsoid = |centre: Vec3, radii: Vec3| {
        body.append(&sphere, Mat4::from_translation(centre) * Mat4::from_scale(radii));
    };

    ellipsoid(Vec3::new(0.0, 3.61, 0.0), Vec3::new(0.24, 0.29, 0.26)); // head
    ellipsoid(Vec3::new(0.0, 2.66, 0.0), Vec3::new(0.46, 0.62, 0.28)); // torso
    ellipsoid(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.38, 0.25, 0.25)); // pelvis
    for side in [-1.0, 1.0] {
        let x = |v: f32| side * v;
        ellipsoid(Vec3::new(x(0.50), 3.10, 0.0), Vec3::splat(0.15)); // shoulder
        ellipsoid(Vec3::new(x(0.88), 1.70, -0.07), Vec3::new(0.07, 0.13, 0.09)); // hand
        ellipsoid(Vec3::new(x(0.25), 0.09, -0.10), Vec3::new(0.12, 0.09, 0.24)); // foot
    }

    let mut limb = |from: Vec3, to: Vec3, from_radius: f32, to_radius: f32| {
        let axis = to - from;
        let capsule = tapered_capsule(axis.length(), from_radius, to_radius, SEGMENTS, 6);
        let rotation = Quat::from_rotation_arc(Vec3::Y, axis.normalize());
        body.append(&capsule, Mat4::from_rotation_translation(rotation, from));
    };
    limb(Vec3::new(0.0, 3.20, 0.0), Vec3::new(0.0, 3.40, 0.0), 0.11, 0.09); // neck
    for side in [-1.0, 1.0] {
        let at = |x: f32, y: f32, z: f32| Vec3::new(side * x, y, z);
        let (hip, knee, ankle) = (at(0.21, 1.98, 0.0), at(0.23, 1.05, -0.02), at(0.25, 0.16, 0.02));
        let (shoulder, elbow, wrist) = (at(0.54, 3.10, 0.0), at(0.74, 2.48, 0.04), at(0.86, 1.86, -0.06));
        limb(hip, knee, 0.17, 0.13);
        limb(knee, ankle, 0.13, 0.09);
        limb(shoulder, elbow, 0.11, 0.09);
        limb(elbow, wrist, 0.09, 0.07);
    }
    body
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_has_lab_height_and_stands_on_the_ground() {
        let figure = humanoid();
        let (lo, hi) = figure.bounds();
        assert!(lo.y.abs() < 1e-3, "feet at y = 0, got {}", lo.y);
        assert!((hi.y - HEIGHT).abs() < 1e-3, "top at {HEIGHT}, got {}", hi.y);
        // Arms stand out from the torso so the shadow shows them.
        assert!(hi.x > 0.9 && lo.x < -0.9);
        assert!((3_000..30_000).contains(&figure.triangle_count()), "{}", figure.triangle_count());
    }
}
