//! The pictures a lab can show. On its own, below the lab descriptions (which list their
//! views) and the requests (which ask for one).

/// What to show: in files spelt as the manifests' outputs and the reports spell them
/// (`depth_map`), on command lines as every other value there (`shadelab-render --view
/// final|depth-map|shadow-term|direction`, the file's spelling accepted too).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum View {
    /// The lit scene from the camera.
    #[default]
    Final,
    /// The light's depth map (the debug view for Task 1).
    #[value(alias = "depth_map")]
    DepthMap,
    /// The shadow coefficient alone: white lit, black shadowed.
    #[value(alias = "shadow_term")]
    ShadowTerm,
    /// A direction the lab computes per pixel (the lookup direction of the environment lab,
    /// the perturbed normal of the normal-mapping lab), as x, y, z in red, green, blue.
    Direction,
}

impl View {
    pub const ALL: [View; 4] = [View::Final, View::DepthMap, View::ShadowTerm, View::Direction];

    /// The view's name on its button (the depth map keeps the T key of the original lab).
    pub fn label(self) -> &'static str {
        match self {
            View::Final => "final image",
            View::ShadowTerm => "shadow term",
            View::DepthMap => "depth map (T)",
            View::Direction => "direction",
        }
    }

    /// Whether the view shows where shadows fall (and so needs the shadow map drawn).
    pub fn shows_shadows(self) -> bool {
        matches!(self, View::Final | View::ShadowTerm)
    }
}
