//! The chrome space ship of the environment-mapping lab: a flattened body with a long tapering
//! nose, swept wings and two engine pods at the rear. Model space: long axis along +x (nose at
//! x = +3.5, pods end at x = -3.5), about 7 x 0.6 x 2.8 units.

use crate::mesh::Mesh;
use crate::shapes::{lathe, tapered_capsule, uv_sphere};
use glam::{Mat4, Quat, Vec2, Vec3};

pub fn ship() -> Mesh {
    // Body: a surface of revolution along +y, turned onto +x and flattened.
    let length = 6.6;
    let profile: Vec<Vec2> = (0..=40)
        .map(|i| {
            let h = length * i as f32 / 40.0;
            let r = if h < 2.2 {
                0.42 + 0.08 * (h / 2.2)
            } else {
                0.5 * (1.0 - ((h - 2.2) / (length - 2.2)).powf(1.6)).max(0.0).sqrt()
            };
            Vec2::new(r, h)
        })
        .collect();
    let mut closed = vec![Vec2::new(0.0, 0.0)];
    closed.extend(profile);
    let body = lathe(&closed, 32);
    let onto_x = Mat4::from_quat(Quat::from_rotation_z(-std::f32::consts::FRAC_PI_2));

    let mut ship = Mesh::default();
    ship.append(
        &body,
        Mat4::from_translation(Vec3::new(-3.1, 0.0, 0.0)) * Mat4::from_scale(Vec3::new(1.0, 0.6, 1.6)) * onto_x,
    );
    // Wings: one flat ellipsoid under the body.
    ship.append(
        &uv_sphere(32, 12),
        Mat4::from_translation(Vec3::new(-1.0, -0.05, 0.0)) * Mat4::from_scale(Vec3::new(1.3, 0.05, 1.15)),
    );
    // Engine pods.
    let pod = tapered_capsule(1.9, 0.26, 0.2, 24, 6);
    for z in [-1.12, 1.12] {
        ship.append(
            &pod,
            Mat4::from_translation(Vec3::new(-3.24, -0.05, z)) * Mat4::from_scale(Vec3::new(1.0, 0.8, 1.0)) * onto_x,
        );
    }
    ship
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ship_has_the_labs_proportions() {
        let (lo, hi) = ship().bounds();
        let size = hi - lo;
        assert!((size.x - 7.0).abs() < 0.1, "length {}", size.x);
        assert!((size.z - 2.8).abs() < 0.15, "width {}", size.z);
        assert!((size.y - 0.6).abs() < 0.1, "height {}", size.y);
        assert!(hi.x > 3.4 && lo.x < -3.4);
    }
}
