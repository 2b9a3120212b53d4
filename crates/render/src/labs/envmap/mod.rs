//! Environment mapping: Tasks 3.1–3.3 in `envmap.wgsl`. The sky sphere is drawn with the
//! camera ray and the ship with the reflected ray, both looked up in the star-field cube map.

use super::{Control, Draw, LabSpec, LabView, Module};
use crate::passes::{TYPES, bindings};
use crate::shader::{ModuleSpec, Source};
use crate::view::View;

/// The direction view's entry point reuses the student's functions.
const DIRECTION: Source =
    Source::Framework { path: "crates/render/src/labs/envmap/direction.wgsl", text: include_str!("direction.wgsl") };

pub const LAB: LabSpec = LabSpec {
    name: "envmap",
    files: &["envmap.wgsl"],
    scene: "envmap",
    shadow_pass: None,
    main_pass: Module {
        spec: ModuleSpec {
            label: "environment",
            entry_points: &[
                (naga::ShaderStage::Vertex, "vs_main"),
                (naga::ShaderStage::Fragment, "fs_main"),
                (naga::ShaderStage::Fragment, "fs_direction"),
            ],
            bindings: &[bindings::CAMERA, bindings::TEXTURE_CUBE, bindings::TEXTURE_SAMPLER, bindings::OBJECT],
        },
        sources: &[TYPES, Source::Student("envmap.wgsl"), DIRECTION],
    },
    entry_points: ("vs_main", "fs_main"),
    views: &[LabView {
        view: View::Direction,
        draw: Draw::Fragment("fs_direction"),
        shows: "the direction the environment is looked up in, per pixel",
    }],
    controls: &[Control::Mipmaps, Control::Anisotropy],
};
