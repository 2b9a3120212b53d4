//! Host mirrors of the uniform structs in `types.wgsl`, byte for byte.
//!
//! WGSL aligns a `vec3<f32>` to 16 bytes, so each is stored as `[f32; 4]` here with the fourth
//! lane unused — except where WGSL packs the next scalar into it (`Material::shininess`).

//!
//! Only the layouts: what a frame puts in them is `frame_uniforms`, which reads the scene, so
//! that the binding tables (and the lab descriptions that list them) need nothing of it.

use bytemuck::{Pod, Zeroable};

type Mat = [[f32; 4]; 4];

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
    /// Uniform buffers are sized in 16-byte steps (WebGL2 binds no other).
    pub _pad: [f32; 2],
}

/// Values a lab's inspector can write (`values` in `passes/inspect/probe.wgsl`).
pub const MAX_PROBE_VALUES: usize = 24;
/// The probe buffer's header: the pixel (8 bytes), the depth and the hit flag; then the values.
pub const PROBE_HEADER_BYTES: u64 = 16;
/// The probe buffer's size, which its binding declares.
pub const PROBE_BYTES: u64 = PROBE_HEADER_BYTES + MAX_PROBE_VALUES as u64 * 16;

/// Byte size of a uniform struct, for bind group layouts and interface checks.
pub const fn size_of<T>() -> u64 {
    std::mem::size_of::<T>() as u64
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
        assert_eq!(size("ShadowParams"), size_of::<ShadowParamsUniform>());
        let depth_view = [include_str!("fullscreen.wgsl"), include_str!("depth_view/depth_view.wgsl")].concat();
        let depth_view = naga::front::wgsl::parse_str(&depth_view).unwrap();
        let (_, ty) = depth_view.types.iter().find(|(_, t)| t.name.as_deref() == Some("DepthView")).unwrap();
        assert_eq!(ty.inner.size(depth_view.to_ctx()) as u64, size_of::<DepthViewUniform>());
        let uniforms = [
            size_of::<CameraUniform>(),
            size_of::<LightUniform>(),
            size_of::<ObjectUniform>(),
            size_of::<ShadowParamsUniform>(),
            size_of::<DepthViewUniform>(),
            size_of::<TextureParamsUniform>(),
        ];
        assert!(uniforms.iter().all(|size| size % 16 == 0), "WebGL2 binds uniform buffers in 16-byte steps");
    }
}
