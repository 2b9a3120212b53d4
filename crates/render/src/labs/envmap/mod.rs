//! Environment mapping: Tasks 3.1–3.3 in `envmap.wgsl`. The sky sphere is drawn with the
//! camera ray and the ship with the reflected ray, both looked up in the star-field cube map.

use super::{Control, Draw, Inspector, LabSpec, LabView, Module, Parameter};
use crate::inspect::value::{Quantity, Value};
use crate::passes::{TYPES, bindings};
use crate::shader::{Binding, ModuleSpec, Source};
use crate::view::View;

/// The direction view's entry point reuses the student's functions.
const DIRECTION: Source =
    Source::Framework { path: "crates/render/src/labs/envmap/direction.wgsl", text: include_str!("direction.wgsl") };

const MAIN_BINDINGS: [Binding; 4] =
    [bindings::CAMERA, bindings::TEXTURE_CUBE, bindings::TEXTURE_SAMPLER, bindings::OBJECT];
const INSPECTOR_BINDINGS: [Binding; 5] = bindings::with_probe(MAIN_BINDINGS);
const XYZ: &[&str] = &["x", "y", "z"];

/// What `fs_inspect` in inspect.wgsl writes, in task order.
const INSPECTED: &[Value] = &[
    Value { name: "camera ray (world)", task: Some("envmap-3.1"), quantity: Quantity::Direction, components: XYZ },
    Value { name: "normal (world)", task: None, quantity: Quantity::Direction, components: XYZ },
    Value { name: "reflective (1 for the ship)", task: None, quantity: Quantity::Setting, components: &["value"] },
    Value { name: "lookup direction", task: Some("envmap-3.2"), quantity: Quantity::Direction, components: XYZ },
    Value {
        name: "cube face (+X -X +Y -Y +Z -Z) and texel",
        task: None,
        quantity: Quantity::Index,
        components: &["face", "x", "y"],
    },
    Value { name: "mip level (isotropic)", task: None, quantity: Quantity::Level, components: &["level"] },
    Value {
        name: "environment colour",
        task: Some("envmap-3.3"),
        quantity: Quantity::Colour,
        components: &["r", "g", "b"],
    },
];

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
            bindings: &MAIN_BINDINGS,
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
    parameters: &[Parameter::TextureSize, Parameter::Anisotropy],
    inspector: Some(Inspector {
        source: Source::Framework {
            path: "crates/render/src/labs/envmap/inspect.wgsl",
            text: include_str!("inspect.wgsl"),
        },
        bindings: &INSPECTOR_BINDINGS,
        values: INSPECTED,
    }),
};
