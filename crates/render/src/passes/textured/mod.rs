//! The texture-filtering scene's pass: unlit, textured by the scene's image (or, in the
//! mip-level debug mode, by a texture whose levels are solid colours).

use super::{bindings, types_source};
use crate::shader::{ModuleSpec, SourceFile};
use std::sync::Arc;

pub const SPEC: ModuleSpec = ModuleSpec {
    label: "textured",
    entry_points: &[(naga::ShaderStage::Vertex, "vs_textured"), (naga::ShaderStage::Fragment, "fs_textured")],
    bindings: bindings::TEXTURED,
};

pub const ENTRY_POINTS: (&str, &str) = ("vs_textured", "fs_textured");

pub fn sources() -> Vec<Arc<SourceFile>> {
    vec![
        types_source(),
        SourceFile::framework("crates/render/src/passes/textured/textured.wgsl", include_str!("textured.wgsl")),
    ]
}
