//! Which passes and resources a render needs, derived from the scene and the request.
//!
//! Nothing is drawn that the picture does not need: no shadow-map pass without a
//! shadow-casting light and a caster, no main pass when only the depth map is shown.

use crate::scene::{Sampling, Scene, TextureSource};
use std::fmt;

/// What to show.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum View {
    /// The lit scene from the camera.
    #[default]
    Final,
    /// The light's depth map (the debug view for Task 1).
    DepthMap,
    /// The shadow coefficient alone: white lit, black shadowed.
    ShadowTerm,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    ShadowMap {
        size: u32,
    },
    /// Mip levels of the sampled texture, made once, the first time they are sampled.
    MipMaps {
        layers: u32,
    },
    Main,
    DepthView,
}

impl fmt::Display for Pass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Pass::ShadowMap { size } => write!(f, "shadow-map {size}x{size} Depth32Float"),
            Pass::MipMaps { layers } => write!(f, "mipmaps, {layers} layer(s) (once)"),
            Pass::Main => f.write_str("main (lit)"),
            Pass::DepthView => f.write_str("depth-map view"),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    pub passes: Vec<Pass>,
}

impl Plan {
    /// `sampling` is the texture filtering in force (the scene's, or a request's override).
    pub fn new(scene: &Scene, view: View, sampling: Sampling) -> Self {
        let casts = scene.objects.iter().any(|o| o.casts_shadow);
        let shadow = scene.shadow().filter(|_| casts).map(|s| Pass::ShadowMap { size: s.map_size });
        let mips = scene
            .texture
            .as_ref()
            .filter(|_| sampling.mipmaps && view == View::Final)
            .map(|t| Pass::MipMaps { layers: if matches!(t.source, TextureSource::Cube(_)) { 6 } else { 1 } });
        let last = match view {
            View::Final | View::ShadowTerm => Pass::Main,
            View::DepthMap => Pass::DepthView,
        };
        Self { passes: shadow.into_iter().chain(mips).chain([last]).collect() }
    }

    pub fn shadow_map_size(&self) -> Option<u32> {
        self.passes.iter().find_map(|p| match p {
            Pass::ShadowMap { size } => Some(*size),
            _ => None,
        })
    }

    pub fn has_shadow_map(&self) -> bool {
        self.shadow_map_size().is_some()
    }
}
