//! The render passes, one module each, with the WGSL the renderer itself owns next to them.
//!
//! - [`shadow_map`]: casters drawn from the light into a depth texture (uses Task 1.1).
//! - [`lit`]: the main pass, the student's Phong + shadow shader (Tasks 2.x).
//! - [`depth_view`]: the light's depth map shown on screen, to check Task 1.

pub mod bindings;
pub mod depth_view;
pub mod lit;
pub mod shadow_map;
pub mod uniforms;

use crate::shader::SourceFile;
use std::sync::Arc;

/// Colour targets are linear float so metrics see NaN, Inf and values above 1 as they are.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The struct declarations every lab module starts with.
pub fn types_source() -> Arc<SourceFile> {
    SourceFile::framework("crates/render/src/passes/types.wgsl", include_str!("types.wgsl"))
}
