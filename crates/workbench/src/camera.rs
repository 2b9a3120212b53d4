//! The lab's fly camera: drag to turn (0.15° per pixel, pitch within ±89.9°), W/S forward and
//! back, A/D left and right, E/Q up and down (relative to the view), R back to the start.

use glam::DVec3;
use shadelab_render::scene::Camera;

/// Degrees per dragged pixel, as in the original lab.
pub const DEGREES_PER_PIXEL: f64 = 0.15;
const MAX_PITCH: f64 = 89.9;

#[derive(Clone, Debug, PartialEq)]
pub struct FlyCamera {
    pub position: DVec3,
    /// Degrees about +y; 0 looks along +z.
    pub yaw: f64,
    /// Degrees above the horizon.
    pub pitch: f64,
    start: (DVec3, f64, f64),
}

impl FlyCamera {
    /// Starts where the scene's camera stands, looking at its target.
    pub fn from_scene(camera: &Camera) -> Self {
        let position = DVec3::from(camera.position);
        let dir = (DVec3::from(camera.target) - position).normalize_or(DVec3::Z);
        let yaw = dir.x.atan2(dir.z).to_degrees();
        let pitch = dir.y.clamp(-1.0, 1.0).asin().to_degrees().clamp(-MAX_PITCH, MAX_PITCH);
        Self { position, yaw, pitch, start: (position, yaw, pitch) }
    }

    /// Stands at `position` looking along `yaw` and `pitch` (degrees, the pitch kept within
    /// ±89.9°), which R returns to.
    pub fn posed(position: DVec3, yaw: f64, pitch: f64) -> Self {
        let pitch = pitch.clamp(-MAX_PITCH, MAX_PITCH);
        Self { position, yaw, pitch, start: (position, yaw, pitch) }
    }

    /// Stands where `other` stands, looking where it looks (a saved view); R still returns to
    /// this camera's own start.
    pub fn take_pose(&mut self, other: &FlyCamera) {
        (self.position, self.yaw, self.pitch) = (other.position, other.yaw, other.pitch);
    }

    pub fn forward(&self) -> DVec3 {
        let (yaw, pitch) = (self.yaw.to_radians(), self.pitch.to_radians());
        DVec3::new(yaw.sin() * pitch.cos(), pitch.sin(), yaw.cos() * pitch.cos())
    }

    /// Turns by a mouse drag of `dx`, `dy` pixels.
    pub fn drag(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx * DEGREES_PER_PIXEL;
        self.pitch = (self.pitch - dy * DEGREES_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Moves by `amount` (forward, right, up) units, relative to the view.
    pub fn fly(&mut self, forward: f64, right: f64, up: f64) {
        let f = self.forward();
        let r = f.cross(DVec3::Y).normalize_or(DVec3::X);
        let u = r.cross(f);
        self.position += f * forward + r * right + u * up;
    }

    pub fn reset(&mut self) {
        (self.position, self.yaw, self.pitch) = self.start;
    }

    /// The camera for a render, keeping the scene's lens.
    pub fn to_camera(&self, lens: &Camera) -> Camera {
        Camera {
            position: self.position.into(),
            target: (self.position + self.forward()).into(),
            up: [0.0, 1.0, 0.0],
            ..lens.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_looking_at_the_target_and_clamps_pitch() {
        let lens = Camera {
            position: [0.0, 1.0, -10.0],
            target: [0.0, 1.0, 0.0],
            up: [0.0, 1.0, 0.0],
            fovy_deg: 30.0,
            near: 0.01,
            far: 100.0,
        };
        let mut c = FlyCamera::from_scene(&lens);
        assert!((c.forward() - DVec3::Z).length() < 1e-9);
        c.drag(0.0, -10_000.0);
        assert_eq!(c.pitch, MAX_PITCH);
        c.fly(1.0, 0.0, 0.0);
        assert!(c.position.y > 1.9, "forward follows the pitch");
        c.reset();
        assert_eq!(c.position, DVec3::new(0.0, 1.0, -10.0));
        // Dragging right turns right: towards -x when looking along +z.
        c.drag(100.0, 0.0);
        assert!(c.forward().x < 0.0);
    }
}
