//! The render passes every lab is drawn with, one module each, with the WGSL the renderer
//! itself owns next to them. What a lab composes into them lives in [`crate::labs`].
//!
//! - [`shadow_map`]: casters drawn from the light into a depth texture (uses Task 1.1).
//! - [`mesh_pass`]: the scene's meshes drawn from the camera with a lab's main module.
//! - [`depth_view`]: the light's depth map shown on screen, to check Task 1.
//! - [`inspect`]: the pixel inspector, the scene drawn at one pixel with the lab's values
//!   written to a buffer.
//! - [`bindings`]: what each pass binds, as tables; [`uniforms`]: the buffers' layouts.

pub mod bindings;
pub mod depth_view;
pub mod frame_uniforms;
pub mod inspect;
pub mod mesh_pass;
pub mod shadow_map;
pub mod uniforms;

use crate::shader::{Source, SourceFile};
use std::sync::Arc;

/// Colour targets are linear float so metrics see NaN, Inf and values above 1 as they are.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The full-screen triangle's vertex stage (`vs_fullscreen`) for the renderer's own
/// full-screen passes.
pub fn fullscreen_source() -> Arc<SourceFile> {
    SourceFile::framework("crates/render/src/passes/fullscreen.wgsl", include_str!("fullscreen.wgsl"))
}

/// The struct declarations every lab module starts with.
pub const TYPES: Source =
    Source::Framework { path: "crates/render/src/passes/types.wgsl", text: include_str!("types.wgsl") };
