//! What a render is asked for: the picture ([`View`]) and everything else a caller chooses
//! per frame. Upstream of both the plan (which derives the passes from it) and the renderer
//! (which runs them).

use crate::scene::{Camera, Msaa, Sampling, Scene};
use crate::view::View;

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
    /// Also read the light's depth map back into [`crate::Frame::shadow_map`].
    pub read_shadow_map: bool,
    /// Also read the camera's depth buffer back into [`crate::Frame::depth`] (MSAA off only): each
    /// pixel's world position, for tools that check the picture against the geometry.
    pub read_depth: bool,
    /// Replaces the scene's camera (position, target, up, lens).
    pub camera: Option<Camera>,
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
            read_shadow_map: false,
            read_depth: false,
            camera: None,
        }
    }
}
