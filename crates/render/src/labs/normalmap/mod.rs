//! Normal mapping: Tasks 4.1–4.3 in `normalmap.wgsl`. The tangent frame from screen-space
//! derivatives, the normal map's texel decoded and taken out of tangent space, and Phong
//! lighting with the perturbed normal, on a floor and a sphere under an orbiting light.

use super::{Control, Draw, LabSpec, LabView, Module};
use crate::passes::{TYPES, bindings};
use crate::shader::{BindingKind, ModuleSpec, Resource, Source};
use crate::view::View;

/// The normal view's entry point reuses the student's functions.
const NORMAL_VIEW: Source = Source::Framework {
    path: "crates/render/src/labs/normalmap/normal_view.wgsl",
    text: include_str!("normal_view.wgsl"),
};

pub const LAB: LabSpec = LabSpec {
    name: "normalmap",
    files: &["normalmap.wgsl"],
    scene: "normalmap",
    shadow_pass: None,
    main_pass: Module {
        spec: ModuleSpec {
            label: "normal-mapped",
            entry_points: &[
                (naga::ShaderStage::Vertex, "vs_main"),
                (naga::ShaderStage::Fragment, "fs_main"),
                (naga::ShaderStage::Fragment, "fs_direction"),
            ],
            bindings: &[
                bindings::CAMERA,
                bindings::LIGHT,
                bindings::slot(0, 2, BindingKind::Texture2d, Resource::Texture),
                bindings::slot(0, 3, BindingKind::FilteringSampler, Resource::TextureSampler),
                bindings::OBJECT,
            ],
        },
        sources: &[TYPES, Source::Student("normalmap.wgsl"), NORMAL_VIEW],
    },
    entry_points: ("vs_main", "fs_main"),
    views: &[LabView {
        view: View::Direction,
        draw: Draw::Fragment("fs_direction"),
        shows: "the perturbed normal, per pixel, in eye space",
    }],
    controls: &[Control::Mipmaps, Control::Anisotropy],
};
