//! Host-side math in f64: the camera's matrices, and the Pareto front of measured trade-offs.
//!
//! Matrices are built in double precision and rounded to f32 only when uploaded, and view
//! inverses are computed as rigid transforms (transpose the rotation, negate the translation)
//! rather than by a general 4x4 inverse, so that they stay accurate far from the origin.

use glam::{DMat3, DMat4, DVec3, Mat4};

/// A right-handed look-at view matrix that never returns NaN: when `up` is (nearly) parallel
/// to the view direction — a light straight above its target, with up = +y — the up vector is
/// replaced by the world axis least aligned with the view direction.
///
/// Returns `None` only when `eye == target`, where no direction exists.
pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> Option<DMat4> {
    let forward = (target - eye).try_normalize()?;
    let side = forward.cross(up);
    let right = if side.length() > 1e-6 * up.length() {
        side.normalize()
    } else {
        forward.cross(least_aligned_axis(forward)).normalize()
    };
    let true_up = right.cross(forward);
    let rotation = DMat3::from_cols(right, true_up, -forward).transpose();
    Some(DMat4::from_mat3(rotation) * DMat4::from_translation(-eye))
}

/// The world axis least aligned with `dir`: a stable stand-in up vector.
pub fn least_aligned_axis(dir: DVec3) -> DVec3 {
    let a = dir.abs();
    if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    }
}

/// Inverse of a rigid transform (rotation + translation), exact up to rounding.
pub fn rigid_inverse(m: DMat4) -> DMat4 {
    let rotation_t = DMat3::from_mat4(m).transpose();
    let translation = m.w_axis.truncate();
    DMat4::from_mat3(rotation_t) * DMat4::from_translation(-translation)
}

/// A WebGPU perspective projection: right-handed view space, depth mapped to [0, 1].
pub fn perspective(fovy_deg: f64, aspect: f64, near: f64, far: f64) -> DMat4 {
    DMat4::perspective_rh(fovy_deg.to_radians(), aspect, near, far)
}

/// Inverse transpose of the upper 3x3, for transforming normals.
pub fn normal_matrix(m: DMat4) -> DMat4 {
    DMat4::from_mat3(DMat3::from_mat4(m).inverse().transpose())
}

/// Rounds to f32 for upload, refusing non-finite results so a NaN never reaches a shader
/// silently.
pub fn to_gpu(m: DMat4, what: &'static str) -> Result<[[f32; 4]; 4], NonFiniteMatrix> {
    let f: Mat4 = m.as_mat4();
    if f.is_finite() { Ok(f.to_cols_array_2d()) } else { Err(NonFiniteMatrix(what)) }
}

/// A matrix that came out NaN or infinite (or overflows f32), named by what it is.
#[derive(Debug, thiserror::Error)]
#[error("the {0} matrix is not finite; check the scene's positions, planes and scales")]
pub struct NonFiniteMatrix(pub &'static str);

/// Indices of the points `(cost, error)` on the Pareto front (no other point both costs less
/// and errs less), cheapest first: the sweeps' front, and the workbench's chart of it.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0).then(points[a].1.total_cmp(&points[b].1)));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if points[i].1 < best {
            best = points[i].1;
            front.push(i);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_matches_glam_in_the_regular_case() {
        let (eye, target) = (DVec3::new(0.0, 5.0, 7.0), DVec3::ZERO);
        let ours = look_at(eye, target, DVec3::Y).unwrap();
        let glam = DMat4::look_at_rh(eye, target, DVec3::Y);
        assert!(ours.abs_diff_eq(glam, 1e-12));
    }

    #[test]
    fn look_at_straight_down_is_finite_and_orthonormal() {
        let m = look_at(DVec3::new(0.0, 8.0, 0.0), DVec3::ZERO, DVec3::Y).unwrap();
        assert!(m.is_finite());
        let r = DMat3::from_mat4(m);
        assert!((r * r.transpose()).abs_diff_eq(DMat3::IDENTITY, 1e-12));
        // The eye maps to the origin and the target lies straight ahead (-z).
        assert!(m.transform_point3(DVec3::new(0.0, 8.0, 0.0)).length() < 1e-12);
        assert!(m.transform_point3(DVec3::ZERO).abs_diff_eq(DVec3::new(0.0, 0.0, -8.0), 1e-12));
        assert!(look_at(DVec3::ONE, DVec3::ONE, DVec3::Y).is_none());
    }

    #[test]
    fn rigid_inverse_stays_exact_far_from_the_origin() {
        let far = DVec3::new(1e4, -3e4, 2e4);
        let view = look_at(far, far + DVec3::new(1.0, 0.2, 0.3), DVec3::Y).unwrap();
        let product = view * rigid_inverse(view);
        assert!(product.abs_diff_eq(DMat4::IDENTITY, 1e-9));
    }
}
