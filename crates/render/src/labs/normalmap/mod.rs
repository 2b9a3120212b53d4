//! Normal mapping: Tasks 4.1–4.3 in `normalmap.wgsl`. The tangent frame from screen-space
//! derivatives, the normal map's texel decoded and taken out of tangent space, and Phong
//! lighting with the perturbed normal, on a floor and a sphere under an orbiting light.

use super::{Control, Draw, Inspector, LabSpec, LabView, Module, Parameter};
use crate::inspect::value::{Quantity, Value};
use crate::passes::{TYPES, bindings};
use crate::shader::{Binding, BindingKind, ModuleSpec, Resource, Source};
use crate::view::View;

/// The normal view's entry point reuses the student's functions.
const NORMAL_VIEW: Source = Source::Framework {
    path: "crates/render/src/labs/normalmap/normal_view.wgsl",
    text: include_str!("normal_view.wgsl"),
};

const MAIN_BINDINGS: [Binding; 5] = [
    bindings::CAMERA,
    bindings::LIGHT,
    bindings::slot(0, 2, BindingKind::Texture2d, Resource::Texture),
    bindings::slot(0, 3, BindingKind::FilteringSampler, Resource::TextureSampler),
    bindings::OBJECT,
];
const INSPECTOR_BINDINGS: [Binding; 6] = bindings::with_probe(MAIN_BINDINGS);
const XYZ: &[&str] = &["x", "y", "z"];

/// What `fs_inspect` in inspect.wgsl writes, in task order.
const INSPECTED: &[Value] = &[
    Value { name: "eye-space position", task: None, quantity: Quantity::Position, components: XYZ },
    Value { name: "texture coordinates", task: None, quantity: Quantity::Coords, components: &["u", "v"] },
    Value { name: "interpolated normal", task: None, quantity: Quantity::Direction, components: XYZ },
    Value { name: "tangent T", task: Some("normalmap-4.1"), quantity: Quantity::UnitVector, components: XYZ },
    Value { name: "bitangent B", task: Some("normalmap-4.1"), quantity: Quantity::UnitVector, components: XYZ },
    Value { name: "frame normal N", task: Some("normalmap-4.1"), quantity: Quantity::UnitVector, components: XYZ },
    Value { name: "normal-map texel", task: None, quantity: Quantity::Colour, components: &["r", "g", "b"] },
    Value { name: "perturbed normal", task: Some("normalmap-4.2"), quantity: Quantity::Direction, components: XYZ },
    Value { name: "lit colour", task: Some("normalmap-4.3"), quantity: Quantity::Colour, components: &["r", "g", "b"] },
];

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
            bindings: &MAIN_BINDINGS,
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
    parameters: &[Parameter::NormalStrength, Parameter::LightHeight, Parameter::LightOrbit, Parameter::Anisotropy],
    inspector: Some(Inspector {
        source: Source::Framework {
            path: "crates/render/src/labs/normalmap/inspect.wgsl",
            text: include_str!("inspect.wgsl"),
        },
        bindings: &INSPECTOR_BINDINGS,
        values: INSPECTED,
    }),
};
