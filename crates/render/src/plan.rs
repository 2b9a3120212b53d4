//! Which passes and resources a render needs, derived from the scene and the request.
//!
//! Nothing is drawn that the picture does not need: no shadow-map pass without a
//! shadow-casting light and a caster, no main pass when only the depth map is shown.

use crate::scene::Scene;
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
    ShadowMap { size: u32 },
    Main,
    DepthView,
}

impl fmt::Display for Pass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Pass::ShadowMap { size } => write!(f, "shadow-map {size}x{size} Depth32Float"),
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
    pub fn new(scene: &Scene, view: View) -> Self {
        let casts = scene.objects.iter().any(|o| o.casts_shadow);
        let shadow = scene.shadow().filter(|_| casts).map(|s| Pass::ShadowMap { size: s.map_size });
        let last = match view {
            View::Final | View::ShadowTerm => Pass::Main,
            View::DepthMap => Pass::DepthView,
        };
        Self { passes: shadow.into_iter().chain([last]).collect() }
    }

    pub fn has_shadow_map(&self) -> bool {
        self.passes.iter().any(|p| matches!(p, Pass::ShadowMap { .. }))
    }
}
