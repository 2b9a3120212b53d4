//! The render passes, one module each, with the WGSL the renderer itself owns next to them.
//!
//! - [`shadow_map`]: casters drawn from the light into a depth texture (uses Task 1.1).
//! - [`lit`]: the shadow lab's main pass, the student's Phong + shadow shader (Tasks 2.x).
//! - [`environment`]: the environment lab's pass, the student's cube-map shader (Tasks 3.x).
//! - [`textured`]: the texture-filtering scene's unlit textured floor.
//! - [`depth_view`]: the light's depth map shown on screen, to check Task 1.
//!
//! [`mesh_pass`] is what lit, environment and textured share: drawing the scene's meshes.

pub mod bindings;
pub mod depth_view;
pub mod environment;
pub mod lit;
pub mod mesh_pass;
pub mod shadow_map;
pub mod textured;
pub mod uniforms;

use crate::shader::SourceFile;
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
pub fn types_source() -> Arc<SourceFile> {
    SourceFile::framework("crates/render/src/passes/types.wgsl", include_str!("types.wgsl"))
}
