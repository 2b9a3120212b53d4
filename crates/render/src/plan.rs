//! Which passes and textures a render needs, derived from the scene and the request.
//!
//! Nothing is drawn or allocated that the picture does not need: no shadow-map pass or map
//! without a shadow-casting light, a caster and something that shows the shadow; no mip chain
//! unless the texture is sampled with mipmaps; no main pass when only the depth map is shown;
//! no multisampled target without MSAA. [`Plan`]'s `Display` is what `shadelab-render --plan`
//! prints and what the golden files under `crates/render/tests/plans/` hold.

use crate::labs::Draw;
use crate::request::RenderRequest;
use crate::scene::{Sampling, Scene, TextureSource};
use crate::shader::Resource as Bound;
use crate::view::View;
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// The casters into the light's depth map.
    ShadowMap { size: u32, casters: usize },
    /// The scene from the camera.
    Main { objects: usize },
    /// The light's depth map drawn over the viewport.
    DepthView,
}

impl fmt::Display for Pass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Pass::ShadowMap { size, casters } => write!(f, "shadow map {size}x{size}: {casters} caster(s)"),
            Pass::Main { objects } => write!(f, "main: {objects} object(s)"),
            Pass::DepthView => f.write_str("depth-map view"),
        }
    }
}

/// A texture the plan allocates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Texture {
    pub name: &'static str,
    pub format: wgpu::TextureFormat,
    pub width: u32,
    pub height: u32,
    pub layers: u32,
    pub levels: u32,
    pub samples: u32,
}

impl Texture {
    pub fn bytes(&self) -> u64 {
        let texel = u64::from(self.format.block_copy_size(None).unwrap_or(4));
        let base = u64::from(self.width) * u64::from(self.height) * texel * u64::from(self.samples);
        // Each level a quarter of the one above (square power-of-two textures here).
        let chain: u64 = (0..self.levels).map(|l| base >> (2 * l)).sum();
        chain.max(texel) * u64::from(self.layers)
    }
}

impl fmt::Display for Texture {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:<24} {}x{}", self.name, self.width, self.height)?;
        if self.layers > 1 {
            write!(f, "x{}", self.layers)?;
        }
        write!(f, " {:?}", self.format)?;
        if self.levels > 1 {
            write!(f, ", {} levels", self.levels)?;
        }
        if self.samples > 1 {
            write!(f, ", {}x MSAA", self.samples)?;
        }
        write!(f, ": {} bytes", self.bytes())
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    pub passes: Vec<Pass>,
    pub textures: Vec<Texture>,
}

impl Plan {
    /// The plan of `request` on `scene`. `sampling` is the texture filtering in force (the
    /// scene's, or the request's override); `texture_size` the side of the scene's texture
    /// (a cube face), which lives in its file; `colour` what the renderer draws into.
    pub fn new(
        scene: &Scene,
        request: &RenderRequest,
        sampling: Sampling,
        texture_size: Option<u32>,
        colour: crate::passes::ColourTarget,
    ) -> Self {
        let view = request.view;
        let draw = scene.lab.draw(view);
        let casters = scene.objects.iter().filter(|o| o.casts_shadow).count();
        let shown = match draw {
            Some(Draw::LightDepthMap) => true,
            Some(Draw::Fragment(_)) => view.shows_shadows() && scene.objects.iter().any(|o| o.receives_shadow),
            None => false,
        };
        let shadow = scene.shadow().filter(|_| scene.lab.has_shadow_map() && casters > 0 && shown);
        let texture =
            scene.texture.as_ref().zip(texture_size).filter(|_| scene.lab.texture().is_some() && view == View::Final);
        let levels = |size: u32| if sampling.mipmaps { u32::BITS - size.leading_zeros() } else { 1 };

        let mut passes = Vec::new();
        let mut textures = Vec::new();
        if let Some(s) = shadow {
            passes.push(Pass::ShadowMap { size: s.map_size, casters });
            textures.push(Texture {
                name: "shadow map",
                format: crate::passes::DEPTH_FORMAT,
                width: s.map_size,
                height: s.map_size,
                layers: 1,
                levels: 1,
                samples: 1,
            });
        } else if scene.lab.binds(Bound::ShadowMap) {
            // The lab's shader declares the map, so something must be bound: 1x1 at the far plane.
            textures.push(Texture {
                name: "shadow map (placeholder)",
                format: crate::passes::DEPTH_FORMAT,
                width: 1,
                height: 1,
                layers: 1,
                levels: 1,
                samples: 1,
            });
        }
        if let Some((t, size)) = texture {
            let layers = if matches!(t.source, TextureSource::Cube(_)) { 6 } else { 1 };
            let name = if layers == 6 { "cube map" } else { "texture" };
            let format = crate::texture::FORMAT;
            textures.push(Texture {
                name,
                format,
                width: size,
                height: size,
                layers,
                levels: levels(size),
                samples: 1,
            });
            if request.mip_debug {
                textures.push(Texture {
                    name: "mip-level colours",
                    format,
                    width: size,
                    height: size,
                    layers,
                    levels: u32::BITS - size.leading_zeros(),
                    samples: 1,
                });
            }
        }
        passes.push(match draw {
            Some(Draw::LightDepthMap) => Pass::DepthView,
            Some(Draw::Fragment(_)) | None => Pass::Main { objects: scene.objects.len() },
        });

        let ([width, height], samples) = (request.target_size(), request.msaa.samples());
        let target = |name, format, samples| Texture { name, format, width, height, layers: 1, levels: 1, samples };
        textures.push(target("colour", colour.format(), 1));
        if samples > 1 {
            textures.push(target("colour (multisampled)", colour.format(), samples));
        }
        textures.push(target("depth", crate::passes::DEPTH_FORMAT, samples));
        Self { passes, textures }
    }

    pub fn shadow_map_size(&self) -> Option<u32> {
        self.passes.iter().find_map(|p| match p {
            Pass::ShadowMap { size, .. } => Some(*size),
            _ => None,
        })
    }

    pub fn has_shadow_map(&self) -> bool {
        self.shadow_map_size().is_some()
    }

    pub fn bytes(&self) -> u64 {
        self.textures.iter().map(Texture::bytes).sum()
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "passes:")?;
        for pass in &self.passes {
            writeln!(f, "  {pass}")?;
        }
        writeln!(f, "textures:")?;
        for texture in &self.textures {
            writeln!(f, "  {texture}")?;
        }
        writeln!(f, "total: {} bytes", self.bytes())
    }
}
