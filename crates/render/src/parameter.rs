//! The numbers of a scene that a workbench turns live and a task may accept a range of: each
//! one's name and range, so a slider, a manifest and a render request mean the same value.
//! Where each lies in a scene is [`crate::scene`]'s (`Parameter::get`, `Parameter::set`).

use serde::{Deserialize, Serialize};

/// A number of a scene: the lab's description lists those its workbench shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Parameter {
    /// `shadow.bias` in the shaders: subtracted from the fragment's light-space depth before
    /// the compare (acne below the right value, peter-panning above).
    #[serde(rename = "shadow.bias")]
    ShadowBias,
    /// The shadow's filter, by its index in [`SHADOW_FILTERS`]: hard compare (PCF off, as the P
    /// switch turns it) or the kernel PCF runs (`PcfKernel`).
    #[serde(rename = "shadow.filter")]
    ShadowFilter,
    /// The light's depth map's side in texels: its resolution on the floor.
    #[serde(rename = "shadow.map_size")]
    ShadowMapSize,
    /// The light's height above the floor's plane (its y at t = 0).
    #[serde(rename = "light.height")]
    LightHeight,
    /// How fast the light orbits the y axis, degrees per second.
    #[serde(rename = "light.orbit_deg_per_s")]
    LightOrbit,
    /// The texture's anisotropic filtering: the most samples along a footprint's long axis
    /// (1 is off; more than 1 needs mipmaps).
    #[serde(rename = "texture.anisotropy")]
    Anisotropy,
    /// The texture's side (a cube face's) as drawn, in texels: the asset's own mip level of
    /// that side, so each step down is a quarter of the texels, blurrier up close.
    #[serde(rename = "texture.size")]
    TextureSize,
    /// How steep a normal map's bumps are drawn: its tangent-space x and y scaled by this
    /// (0 flat, 1 the map as made).
    #[serde(rename = "texture.normal_strength")]
    NormalStrength,
}

/// The shadow filters by [`Parameter::ShadowFilter`]'s value, as the panel names them: the
/// sweep's five (`shadelab-sweep`), the lab's own 3x3 among them.
pub const SHADOW_FILTERS: [&str; 5] = ["hard compare", "2x2 hardware", "3x3", "5x5", "Poisson 16"];

/// The values a [`Parameter`] takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Any number between the two, shown on a logarithmic scale (every decade alike) when
    /// `logarithmic`.
    Continuous { min: f64, max: f64, logarithmic: bool },
    /// One of these.
    Steps(&'static [f64]),
}

impl Range {
    /// The value of the range nearest to `value`.
    pub fn clamp(self, value: f64) -> f64 {
        match self {
            Range::Continuous { min, max, .. } => value.clamp(min, max),
            Range::Steps(steps) => {
                let distance = |s: &f64| (s - value).abs();
                steps.iter().copied().min_by(|a, b| distance(a).total_cmp(&distance(b))).unwrap_or(value)
            }
        }
    }
}

impl Parameter {
    /// As manifests spell it.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::ShadowBias => "shadow.bias",
            Parameter::ShadowFilter => "shadow.filter",
            Parameter::ShadowMapSize => "shadow.map_size",
            Parameter::LightHeight => "light.height",
            Parameter::LightOrbit => "light.orbit_deg_per_s",
            Parameter::Anisotropy => "texture.anisotropy",
            Parameter::TextureSize => "texture.size",
            Parameter::NormalStrength => "texture.normal_strength",
        }
    }

    /// The expression that reads it in the shaders, for those the shaders read as a number
    /// (the others change what is drawn, not a uniform).
    pub fn in_shaders(self) -> Option<&'static str> {
        match self {
            Parameter::ShadowBias => Some("shadow.bias"),
            Parameter::ShadowFilter
            | Parameter::ShadowMapSize
            | Parameter::LightHeight
            | Parameter::LightOrbit
            | Parameter::Anisotropy
            | Parameter::TextureSize
            | Parameter::NormalStrength => None,
        }
    }

    /// As the workbench's panel labels it.
    pub fn label(self) -> &'static str {
        match self {
            Parameter::ShadowBias => "depth bias",
            Parameter::ShadowFilter => "shadow filter",
            Parameter::ShadowMapSize => "shadow map (texels a side)",
            Parameter::LightHeight => "light height",
            Parameter::LightOrbit => "light orbit (degrees/s)",
            Parameter::Anisotropy => "anisotropic filtering (samples)",
            Parameter::TextureSize => "texture size (texels a side)",
            Parameter::NormalStrength => "normal map strength",
        }
    }

    /// What the panel calls a step's value, where it is a name rather than a number.
    pub fn step_label(self, value: f64) -> Option<&'static str> {
        match self {
            Parameter::ShadowFilter => SHADOW_FILTERS.get(value as usize).copied(),
            _ => None,
        }
    }

    /// The values it may take: the bias over the decades where acne turns into
    /// peter-panning, the map sizes the sweep measured, heights that keep the light above
    /// the floor and below the camera's far view, the anisotropy levels WebGPU allows, the
    /// texture sides from a 64² face up to the lab's 1024² assets, a normal map from flat to
    /// three times as steep.
    pub fn range(self) -> Range {
        match self {
            Parameter::ShadowBias => Range::Continuous { min: 1e-5, max: 0.05, logarithmic: true },
            Parameter::ShadowFilter => Range::Steps(&[0.0, 1.0, 2.0, 3.0, 4.0]),
            Parameter::ShadowMapSize => Range::Steps(&[256.0, 512.0, 1024.0, 2048.0, 4096.0]),
            Parameter::LightHeight => Range::Continuous { min: 1.0, max: 12.0, logarithmic: false },
            Parameter::LightOrbit => Range::Continuous { min: -180.0, max: 180.0, logarithmic: false },
            Parameter::Anisotropy => Range::Steps(&[1.0, 2.0, 4.0, 8.0, 16.0]),
            Parameter::TextureSize => Range::Steps(&[64.0, 128.0, 256.0, 512.0, 1024.0]),
            Parameter::NormalStrength => Range::Continuous { min: 0.0, max: 3.0, logarithmic: false },
        }
    }
}
