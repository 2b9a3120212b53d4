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

/// What a renderer's colour target holds its display values in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ColourTarget {
    /// `Rgba16Float`, what the grader, the sweeps and the inspector's picture read: metrics
    /// see NaN, Inf and values above 1 as they are.
    #[default]
    Float,
    /// `Rgba8Unorm`, for pictures only shown: half the bytes of a float sample, which a CPU
    /// rasteriser pays for in every sample it writes and resolves (with 4x MSAA, 16 bytes a
    /// pixel against 32). The values are the float target's, clamped to [0, 1] and rounded
    /// to 8 bits, which is what showing them does anyway.
    Display,
}

impl ColourTarget {
    pub fn format(self) -> wgpu::TextureFormat {
        match self {
            ColourTarget::Float => wgpu::TextureFormat::Rgba16Float,
            ColourTarget::Display => wgpu::TextureFormat::Rgba8Unorm,
        }
    }

    /// The bytes of one texel of [`ColourTarget::format`].
    pub fn bytes_per_texel(self) -> u32 {
        match self {
            ColourTarget::Float => 8,
            ColourTarget::Display => 4,
        }
    }
}
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The full-screen triangle's vertex stage (`vs_fullscreen`) for the renderer's own
/// full-screen passes.
pub fn fullscreen_source() -> Arc<SourceFile> {
    SourceFile::framework("crates/render/src/passes/fullscreen.wgsl", include_str!("fullscreen.wgsl"))
}

/// The struct declarations every lab module starts with.
pub const TYPES: Source =
    Source::Framework { path: "crates/render/src/passes/types.wgsl", text: include_str!("types.wgsl") };
