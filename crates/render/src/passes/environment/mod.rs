//! The environment-mapping lab's pass: the student's `envmap.wgsl` (Tasks 3.1–3.3) draws the
//! sky sphere with the camera ray and the ship with the reflected ray, both looked up in the
//! star-field cube map.

use super::{bindings, types_source};
use crate::shader::{ModuleSpec, SourceFile};
use std::sync::Arc;

pub const SPEC: ModuleSpec = ModuleSpec {
    label: "environment",
    entry_points: &[
        (naga::ShaderStage::Vertex, "vs_main"),
        (naga::ShaderStage::Fragment, "fs_main"),
        (naga::ShaderStage::Fragment, "fs_direction"),
    ],
    bindings: bindings::ENVIRONMENT,
};

pub const ENTRY_POINTS: (&str, &str) = ("vs_main", "fs_main");
/// The fragment entry point of the direction view.
pub const DIRECTION: &str = "fs_direction";

/// The module's files: the shared types, the student's shader, and the direction view's entry
/// point that reuses the student's functions.
pub fn sources(shader: &Arc<SourceFile>) -> Vec<Arc<SourceFile>> {
    vec![
        types_source(),
        Arc::clone(shader),
        SourceFile::framework("crates/render/src/passes/environment/direction.wgsl", include_str!("direction.wgsl")),
    ]
}
