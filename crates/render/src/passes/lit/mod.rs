//! The main pass of the shadow lab: the student's `vs_main`/`fs_main` (Tasks 2.2–2.5 and the
//! PCF extra) drawing every object with Phong lighting and the shadow-map lookup.

use super::{bindings, types_source};
use crate::shader::{ModuleSpec, SourceFile};
use std::sync::Arc;

pub const SPEC: ModuleSpec = ModuleSpec {
    label: "main",
    entry_points: &[
        (naga::ShaderStage::Vertex, "vs_main"),
        (naga::ShaderStage::Fragment, "fs_main"),
        (naga::ShaderStage::Fragment, "fs_shadow_term"),
    ],
    bindings: bindings::LIT,
};

pub const ENTRY_POINTS: (&str, &str) = ("vs_main", "fs_main");
/// The fragment entry point of the shadow-term view.
pub const SHADOW_TERM: &str = "fs_shadow_term";
/// What the shadow-term view shows where the surface faces away from the light (keep in step
/// with `DONT_CARE` in shadow_term.wgsl).
pub const DONT_CARE: [f32; 3] = [0.25, 0.25, 1.0];

/// The module's files: the shared types, the student's light camera, the student's shader,
/// and the shadow-term entry point that reuses the student's functions.
pub fn sources(light_camera: &Arc<SourceFile>, shader: &Arc<SourceFile>) -> Vec<Arc<SourceFile>> {
    vec![
        types_source(),
        Arc::clone(light_camera),
        Arc::clone(shader),
        SourceFile::framework("crates/render/src/passes/lit/shadow_term.wgsl", include_str!("shadow_term.wgsl")),
    ]
}
