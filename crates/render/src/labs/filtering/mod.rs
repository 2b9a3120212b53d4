//! The texture-filtering demonstration: no student code, the renderer's own unlit textured
//! floor, to see mipmapping and anisotropic filtering (or, coloured, which level is read).

use super::{Control, LabSpec, Module, Parameter};
use crate::passes::{TYPES, bindings};
use crate::shader::{ModuleSpec, Source};

const TEXTURED: Source =
    Source::Framework { path: "crates/render/src/labs/filtering/textured.wgsl", text: include_str!("textured.wgsl") };

pub const LAB: LabSpec = LabSpec {
    name: "filtering",
    files: &[],
    scene: "filtering",
    shadow_pass: None,
    main_pass: Module {
        spec: ModuleSpec {
            label: "textured",
            entry_points: &[(naga::ShaderStage::Vertex, "vs_textured"), (naga::ShaderStage::Fragment, "fs_textured")],
            bindings: &[
                bindings::CAMERA,
                bindings::TEXTURE_2D,
                bindings::TEXTURE_SAMPLER,
                bindings::TEXTURE_PARAMS,
                bindings::OBJECT,
            ],
        },
        sources: &[TYPES, TEXTURED],
    },
    entry_points: ("vs_textured", "fs_textured"),
    views: &[],
    controls: &[Control::Mipmaps, Control::Anisotropy, Control::MipLevelColours],
    parameters: &[Parameter::Anisotropy],
    inspector: None,
};
