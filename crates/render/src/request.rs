//! What a render is asked for: the picture ([`View`]) and everything else a caller chooses
//! per frame. Upstream of both the plan (which derives the passes from it) and the renderer
//! (which runs them).

use crate::scene::{Camera, Msaa, Sampling, Scene, Tuning};
use crate::view::View;
use glam::{DMat4, DVec4};

/// One picture to make.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderRequest {
    /// Seconds since the scene's start (drives the light's orbit and the objects' spin).
    pub time: f64,
    pub width: u32,
    pub height: u32,
    pub msaa: Msaa,
    pub view: View,
    /// Overrides the scene's PCF switch.
    pub pcf: Option<bool>,
    /// Overrides the scene's texture filtering (the lab's M and I keys).
    pub sampling: Option<Sampling>,
    /// Shows which mip level is read, by colouring each level (texture-filtering scene).
    pub mip_debug: bool,
    /// Replaces some of the scene's numbers (the workbench's parameters panel): the bias, the
    /// shadow map's size, the light's height and orbit.
    pub tuning: Tuning,
    /// Also read the light's depth map back into [`crate::Frame::shadow_map`].
    pub read_shadow_map: bool,
    /// Also read the camera's depth buffer back into [`crate::Frame::depth`] (MSAA off only): each
    /// pixel's world position, for tools that check the picture against the geometry.
    pub read_depth: bool,
    /// Replaces the scene's camera (position, target, up, lens).
    pub camera: Option<Camera>,
    /// Draws only this part of the `width` x `height` picture, with the same pixels there:
    /// the picture made is the part's size. For a view that shows part of each of two
    /// pictures (the workbench's wipe), so that each costs only what is on screen.
    pub crop: Option<Crop>,
}

/// A rectangle of a picture, in pixels from its top-left corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Crop {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Crop {
    /// Whether the rectangle is not empty, lies within a `width` x `height` picture and starts
    /// at even pixels: GPUs take a fragment's derivatives (the mip level) over 2 x 2 quads
    /// from the target's corner, so only an even start keeps the whole picture's quads.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        self.x.is_multiple_of(2)
            && self.y.is_multiple_of(2)
            && self.width > 0
            && self.height > 0
            && self.x.checked_add(self.width).is_some_and(|right| right <= width)
            && self.y.checked_add(self.height).is_some_and(|bottom| bottom <= height)
    }

    /// The clip-space transform that maps the whole picture's projection to the part's: the
    /// part's rectangle of normalised device coordinates is scaled to fill [-1, 1]², so each
    /// of its pixels covers the same view ray as in the whole picture.
    pub fn clip_transform(&self, width: u32, height: u32) -> DMat4 {
        let [w, h] = [f64::from(width), f64::from(height)];
        let [sx, sy] = [w / f64::from(self.width), h / f64::from(self.height)];
        // The part's centre in the whole picture's device coordinates (y points up there).
        let cx = (2.0 * f64::from(self.x) + f64::from(self.width)) / w - 1.0;
        let cy = 1.0 - (2.0 * f64::from(self.y) + f64::from(self.height)) / h;
        DMat4::from_cols(
            DVec4::new(sx, 0.0, 0.0, 0.0),
            DVec4::new(0.0, sy, 0.0, 0.0),
            DVec4::new(0.0, 0.0, 1.0, 0.0),
            DVec4::new(-sx * cx, -sy * cy, 0.0, 1.0),
        )
    }
}

impl RenderRequest {
    pub fn new(scene: &Scene, width: u32, height: u32, time: f64) -> Self {
        Self {
            time,
            width,
            height,
            msaa: scene.msaa,
            view: View::Final,
            pcf: None,
            sampling: None,
            mip_debug: false,
            tuning: Tuning::default(),
            read_shadow_map: false,
            read_depth: false,
            camera: None,
            crop: None,
        }
    }

    /// The size of the picture made: the crop's, or the whole picture's.
    pub fn target_size(&self) -> [u32; 2] {
        self.crop.map_or([self.width, self.height], |c| [c.width, c.height])
    }
}
