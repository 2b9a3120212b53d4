//! Scenes as data: the JSON files under `tasks/scenes/` deserialize into these types.
//!
//! A scene says what is in the world (camera, light, objects) and how it moves; it says
//! nothing about passes or GPU resources — those are derived from it (see [`crate::plan`]).

mod animate;
mod parameter;

pub use animate::{FrameState, ObjectState};
pub use parameter::Tuning;

use crate::labs::{Lab, PcfKernel};
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    /// The lab whose shaders draw this scene (its folder name under `shaders/` and `solutions/`).
    pub lab: Lab,
    pub camera: Camera,
    pub clear_color: [f64; 3],
    #[serde(default)]
    pub light: Option<Light>,
    pub objects: Vec<Object>,
    /// The texture the lab samples (the environment cube map, the filtering scene's floor).
    #[serde(default)]
    pub texture: Option<Texturing>,
    /// Samples per pixel of the main pass.
    #[serde(default)]
    pub msaa: Msaa,
}

/// A sampled texture and how it is filtered.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Texturing {
    pub source: TextureSource,
    #[serde(default)]
    pub sampling: Sampling,
    /// How often the texture repeats across an object's [0, 1] uv range.
    #[serde(default = "one_f64")]
    pub uv_repeat: f64,
    /// The side it is drawn at, in texels (a cube face's): the asset's mip level of that side,
    /// each size below the asset's half the one above; the asset's own at its size or more,
    /// or unset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<u32>,
    /// For a normal map: how steep its bumps are drawn, its tangent-space x and y scaled by
    /// this (`TextureData::with_normal_strength`); 1, or unset, the map as it is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_strength: Option<f64>,
}

/// The files of a cube map, `<face>.png` in its folder, in the order of wgpu's layers.
pub const CUBE_FACES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

/// Paths relative to the assets folder.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", try_from = "TextureSourceFields")]
pub enum TextureSource {
    /// A folder holding `px.png nx.png py.png ny.png pz.png nz.png`.
    Cube(String),
    /// One image, repeated.
    Image(String),
}

/// A texture source as written: exactly one of its two keys. Read through this so that an
/// unknown key is named and a missing one is explained (serde's own message for an enum is
/// "expected value").
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TextureSourceFields {
    cube: Option<String>,
    image: Option<String>,
}

impl TryFrom<TextureSourceFields> for TextureSource {
    type Error = &'static str;

    fn try_from(fields: TextureSourceFields) -> Result<Self, Self::Error> {
        match (fields.cube, fields.image) {
            (Some(folder), None) => Ok(TextureSource::Cube(folder)),
            (None, Some(file)) => Ok(TextureSource::Image(file)),
            _ => Err("a texture source is either {\"cube\": FOLDER} (six faces) or {\"image\": FILE}, one of the two"),
        }
    }
}

/// Texture filtering. Magnification and minification are always linear; mipmapping adds
/// linear filtering between levels (trilinear). Without it only level 0 is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    #[serde(default)]
    pub mipmaps: bool,
    /// Maximum anisotropy, 1 (off) to 16.
    #[serde(default = "one_u16")]
    pub anisotropy: u16,
}

impl Default for Sampling {
    fn default() -> Self {
        Self { mipmaps: false, anisotropy: 1 }
    }
}

impl Sampling {
    /// WebGPU allows anisotropy only when every filter is linear, the mipmap filter included.
    pub fn validate(&self) -> Result<(), InvalidSampling> {
        if !(1..=16).contains(&self.anisotropy) {
            return Err(InvalidSampling::Anisotropy(self.anisotropy));
        }
        if self.anisotropy > 1 && !self.mipmaps {
            return Err(InvalidSampling::AnisotropyWithoutMipmaps(self.anisotropy));
        }
        Ok(())
    }
}

/// Sampler settings WebGPU refuses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum InvalidSampling {
    #[error("anisotropy must be 1..=16, got {0}")]
    Anisotropy(u16),
    #[error("anisotropic filtering (x{0}) needs all filters linear, the mipmap filter included: switch mipmapping on")]
    AnisotropyWithoutMipmaps(u16),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub position: [f64; 3],
    pub target: [f64; 3],
    #[serde(default = "up_y")]
    pub up: [f64; 3],
    pub fovy_deg: f64,
    pub near: f64,
    pub far: f64,
}

impl Camera {
    pub fn validate(&self) -> Result<(), InvalidCamera> {
        if !(self.near > 0.0 && self.far > self.near) {
            return Err(InvalidCamera::Range { near: self.near, far: self.far });
        }
        if !(self.fovy_deg > 0.0 && self.fovy_deg < 180.0) {
            return Err(InvalidCamera::FieldOfView(self.fovy_deg));
        }
        Ok(())
    }
}

/// A camera no projection can be made from.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum InvalidCamera {
    #[error("camera: need 0 < near < far, got near {near} far {far}")]
    Range { near: f64, far: f64 },
    #[error("camera: fovy_deg must be in (0, 180), got {0}")]
    FieldOfView(f64),
}

/// A point light that may orbit the y axis and may cast shadows.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// Position at t = 0, world space.
    pub position: [f64; 3],
    pub target: [f64; 3],
    #[serde(default = "up_y")]
    pub up: [f64; 3],
    /// Rotation of the position about the world y axis, degrees per second.
    #[serde(default)]
    pub orbit_deg_per_s: f64,
    pub ambient: [f64; 3],
    pub diffuse: [f64; 3],
    pub specular: [f64; 3],
    /// Present when the light casts shadows.
    #[serde(default)]
    pub shadow: Option<Shadow>,
    /// A small emissive sphere drawn at the light's position.
    #[serde(default)]
    pub marker: Option<Marker>,
}

/// The light's camera and its depth map.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shadow {
    pub map_size: u32,
    pub fovy_deg: f64,
    pub near: f64,
    pub far: f64,
    /// Subtracted from the fragment's light-space depth before the compare.
    pub bias: f64,
    /// Percentage-closer filtering (the lab's extra task, 3x3 unless `kernel` names another).
    #[serde(default)]
    pub pcf: bool,
    /// The kernel PCF runs: the lab's own `shadow_coefficient_pcf`, or one of the framework's
    /// put in its place on both sides (its 2x2 hardware kernel also makes the comparison
    /// sampler filter linearly).
    #[serde(default, skip_serializing_if = "PcfKernel::is_the_labs")]
    pub kernel: PcfKernel,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Marker {
    pub mesh: String,
    pub radius: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    pub name: String,
    /// File name under `assets/meshes/`.
    pub mesh: String,
    #[serde(default)]
    pub transform: Transform,
    /// Rotation about the object's own vertical axis, degrees per second.
    #[serde(default)]
    pub spin_deg_per_s: f64,
    pub material: Material,
    /// Drawn into the light's depth map.
    #[serde(default)]
    pub casts_shadow: bool,
    /// Darkened where the depth map says it is in shadow; `false` lights it everywhere.
    #[serde(default = "yes")]
    pub receives_shadow: bool,
    /// Mirrors the environment (the ship) rather than showing it directly (the sky).
    #[serde(default)]
    pub reflective: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transform {
    #[serde(default)]
    pub translation: [f64; 3],
    #[serde(default)]
    pub rotation_y_deg: f64,
    #[serde(default = "one")]
    pub scale: [f64; 3],
}

impl Default for Transform {
    fn default() -> Self {
        Self { translation: [0.0; 3], rotation_y_deg: 0.0, scale: one() }
    }
}

/// Phong material, in the terms of the lab's framework.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    #[serde(default = "default_ambient")]
    pub ambient: [f64; 3],
    pub diffuse: [f64; 3],
    #[serde(default)]
    pub specular: [f64; 3],
    #[serde(default)]
    pub emission: [f64; 3],
    #[serde(default)]
    pub shininess: f64,
}

impl Material {
    /// Pure emission: what the light marker uses.
    pub fn emissive(colour: [f64; 3]) -> Self {
        Self { ambient: [0.0; 3], diffuse: [0.0; 3], specular: [0.0; 3], emission: colour, shininess: 1.0 }
    }
}

/// Multisample count: only the counts WebGPU guarantees exist.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "u32", into = "u32")]
pub enum Msaa {
    Off,
    #[default]
    X4,
}

impl Msaa {
    pub fn samples(self) -> u32 {
        match self {
            Msaa::Off => 1,
            Msaa::X4 => 4,
        }
    }
}

impl TryFrom<u32> for Msaa {
    type Error = String;
    fn try_from(samples: u32) -> Result<Self, String> {
        match samples {
            1 => Ok(Msaa::Off),
            4 => Ok(Msaa::X4),
            n => Err(format!("msaa must be 1 or 4 samples, not {n}")),
        }
    }
}

impl From<Msaa> for u32 {
    fn from(m: Msaa) -> u32 {
        m.samples()
    }
}

fn up_y() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}
fn yes() -> bool {
    true
}
fn one_f64() -> f64 {
    1.0
}
fn one_u16() -> u16 {
    1
}
fn one() -> [f64; 3] {
    [1.0; 3]
}
/// The lab framework's default material ambient.
fn default_ambient() -> [f64; 3] {
    [0.2; 3]
}

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("{path}: {source}")]
    Parse { path: String, source: crate::json::JsonError },
    #[error("{path}: {source}")]
    Invalid { path: String, source: InvalidScene },
}

/// What the types of a scene cannot exclude: ranges and sizes that would make a render
/// meaningless.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InvalidScene {
    #[error(transparent)]
    Camera(#[from] InvalidCamera),
    #[error("light.shadow: need 0 < near < far, got {near} {far}")]
    ShadowRange { near: f64, far: f64 },
    #[error("light.shadow.map_size must be 1..=8192, got {0}")]
    MapSize(u32),
    #[error("texture.sampling: {0}")]
    TextureSampling(InvalidSampling),
    #[error("object {0}: scale must be finite and non-zero")]
    Scale(String),
}

impl Scene {
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read { path: shown.clone(), source })?;
        Self::from_json(shown, &text)
    }

    /// A scene from its JSON text, named `shown` in errors.
    pub fn from_json(shown: String, text: &str) -> Result<Self, SceneError> {
        let scene: Scene =
            crate::json::parse(text).map_err(|source| SceneError::Parse { path: shown.clone(), source })?;
        scene.validate().map_err(|source| SceneError::Invalid { path: shown, source })?;
        Ok(scene)
    }

    /// Checks what the types cannot: ranges and sizes that would make a render meaningless.
    pub fn validate(&self) -> Result<(), InvalidScene> {
        self.camera.validate()?;
        if let Some(shadow) = self.light.as_ref().and_then(|l| l.shadow.as_ref()) {
            if !(shadow.near > 0.0 && shadow.far > shadow.near) {
                return Err(InvalidScene::ShadowRange { near: shadow.near, far: shadow.far });
            }
            if !(1..=8192).contains(&shadow.map_size) {
                return Err(InvalidScene::MapSize(shadow.map_size));
            }
        }
        if let Some(texture) = &self.texture {
            texture.sampling.validate().map_err(InvalidScene::TextureSampling)?;
        }
        for object in &self.objects {
            if object.transform.scale.iter().any(|s| *s == 0.0 || !s.is_finite()) {
                return Err(InvalidScene::Scale(object.name.clone()));
            }
        }
        Ok(())
    }

    /// Every file under the assets folder a render of the scene reads: its meshes (the light's
    /// marker included) and its texture's images. What a cache of its renders must key on.
    pub fn asset_files(&self) -> Vec<std::path::PathBuf> {
        let mut files: Vec<std::path::PathBuf> =
            self.objects.iter().map(|o| Path::new("meshes").join(&o.mesh)).collect();
        if let Some(marker) = self.light.as_ref().and_then(|l| l.marker.as_ref()) {
            files.push(Path::new("meshes").join(&marker.mesh));
        }
        match self.texture.as_ref().map(|t| &t.source) {
            Some(TextureSource::Image(file)) => files.push(file.into()),
            Some(TextureSource::Cube(dir)) => {
                files.extend(CUBE_FACES.iter().map(|f| Path::new(dir).join(format!("{f}.png"))))
            }
            None => {}
        }
        files.sort();
        files.dedup();
        files
    }

    /// The shadow settings when the scene has a shadow-casting light.
    pub fn shadow(&self) -> Option<&Shadow> {
        self.light.as_ref()?.shadow.as_ref()
    }
}
