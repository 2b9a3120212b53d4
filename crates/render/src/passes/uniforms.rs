//! Host mirrors of the uniform structs in `types.wgsl`, byte for byte.
//!
//! WGSL aligns a `vec3<f32>` to 16 bytes, so each is stored as `[f32; 4]` here with the fourth
//! lane unused — except where WGSL packs the next scalar into it (`Material::shininess`).

use crate::math::{NonFiniteMatrix, to_gpu};
use crate::scene::{FrameState, ObjectState, Shadow};
use bytemuck::{Pod, Zeroable};
use glam::DVec3;

type Mat = [[f32; 4]; 4];

fn vec3(v: DVec3) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, 0.0]
}

fn rgb(c: [f64; 3]) -> [f32; 4] {
    vec3(c.into())
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct CameraUniform {
    pub view: Mat,
    pub projection: Mat,
    pub inv_view: Mat,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct LightUniform {
    pub position: [f32; 4],
    pub look_at: [f32; 4],
    pub up: [f32; 4],
    pub ambient: [f32; 4],
    pub diffuse: [f32; 4],
    pub specular: [f32; 4],
    pub projection: Mat,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ShadowParamsUniform {
    pub bias: f32,
    pub pcf_enabled: u32,
    /// Uniform buffers are sized in 16-byte steps.
    pub _pad: [u32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct MaterialUniform {
    pub ambient: [f32; 4],
    pub diffuse: [f32; 4],
    pub specular: [f32; 4],
    pub emission: [f32; 3],
    pub shininess: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ObjectUniform {
    pub model: Mat,
    pub model_view: Mat,
    pub normal_matrix: Mat,
    pub material: MaterialUniform,
    pub receives_shadow: u32,
    pub reflective: u32,
    pub _pad: [u32; 2],
}

/// The filtering scene's texture parameters (`TextureParams` in textured.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct TextureParamsUniform {
    pub uv_repeat: f32,
    pub _pad: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct DepthViewUniform {
    pub near: f32,
    pub far: f32,
    /// Where the target's top-left pixel lies in the whole picture (a cropped request), and
    /// the whole picture's size, in pixels (its aspect ratio letterboxes the map).
    pub origin: [f32; 2],
    pub size: [f32; 2],
}

/// Byte size of a uniform struct, for bind group layouts and interface checks.
pub const fn size_of<T>() -> u64 {
    std::mem::size_of::<T>() as u64
}

impl CameraUniform {
    pub fn new(state: &FrameState) -> Result<Self, NonFiniteMatrix> {
        Ok(Self {
            view: to_gpu(state.view, "camera view")?,
            projection: to_gpu(state.projection, "camera projection")?,
            inv_view: to_gpu(state.inv_view, "inverse camera view")?,
        })
    }
}

impl LightUniform {
    /// The light of the frame; a scene without a light gets a black one.
    pub fn new(state: &FrameState) -> Result<Self, NonFiniteMatrix> {
        let Some(l) = &state.light else {
            return Ok(Self::zeroed());
        };
        Ok(Self {
            position: vec3(l.position),
            look_at: vec3(l.target),
            up: vec3(l.up),
            ambient: vec3(l.ambient),
            diffuse: vec3(l.diffuse),
            specular: vec3(l.specular),
            projection: to_gpu(l.projection, "light projection")?,
        })
    }
}

impl ShadowParamsUniform {
    pub fn new(shadow: Option<&Shadow>, pcf: bool) -> Self {
        Self { bias: shadow.map_or(0.0, |s| s.bias as f32), pcf_enabled: pcf as u32, _pad: [0; 2] }
    }
}

impl ObjectUniform {
    pub fn new(object: &ObjectState) -> Result<Self, NonFiniteMatrix> {
        let m = &object.material;
        Ok(Self {
            model: to_gpu(object.model, "model")?,
            model_view: to_gpu(object.model_view, "model-view")?,
            normal_matrix: to_gpu(object.normal_matrix, "normal")?,
            material: MaterialUniform {
                ambient: rgb(m.ambient),
                diffuse: rgb(m.diffuse),
                specular: rgb(m.specular),
                emission: [m.emission[0] as f32, m.emission[1] as f32, m.emission[2] as f32],
                shininess: m.shininess as f32,
            },
            receives_shadow: object.receives_shadow as u32,
            reflective: object.reflective as u32,
            _pad: [0; 2],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sizes WGSL computes for the structs in types.wgsl.
    #[test]
    fn host_structs_match_wgsl_layout() {
        let module = naga::front::wgsl::parse_str(include_str!("types.wgsl")).unwrap();
        let size = |name: &str| {
            let (_, ty) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap();
            ty.inner.size(module.to_ctx()) as u64
        };
        assert_eq!(size("Camera"), size_of::<CameraUniform>());
        assert_eq!(size("Light"), size_of::<LightUniform>());
        assert_eq!(size("Object"), size_of::<ObjectUniform>());
        assert_eq!(size("Material"), size_of::<MaterialUniform>());
        assert!(size("ShadowParams") <= size_of::<ShadowParamsUniform>());
    }
}
