//! Shadow mapping: Task 1.1 (the light's camera, in `light.wgsl`), Tasks 2.1–2.5 and the PCF
//! extra (the lit shader with the shadow-map lookup, in `shadow.wgsl`).
//!
//! Two passes: the casters drawn from the light into its depth map with the student's light
//! camera, then the scene from the camera with Phong lighting and the shadow term.

mod kernel;

pub use kernel::PcfKernel;

use super::{Control, Draw, Inspector, LabSpec, LabView, Module, Parameter};
use crate::inspect::value::{Quantity, Value};
use crate::passes::{TYPES, bindings, shadow_map};
use crate::shader::{Binding, ModuleSpec, Source};
use crate::view::View;

/// What the shadow-term view shows where the surface faces away from the light (keep in step
/// with `DONT_CARE` in shadow_term.wgsl).
pub const DONT_CARE: [f32; 3] = [0.25, 0.25, 1.0];

const SHADOW_TERM: Source = Source::Framework {
    path: "crates/render/src/labs/shadow/shadow_term.wgsl",
    text: include_str!("shadow_term.wgsl"),
};

const MAIN_BINDINGS: [Binding; 8] = [
    bindings::CAMERA,
    bindings::LIGHT,
    bindings::SHADOW_PARAMS,
    bindings::SHADOW_MAP,
    bindings::SHADOW_SAMPLER,
    bindings::SHADOW_COMPARE,
    bindings::SHADOW_MAP_DEPTH,
    bindings::OBJECT,
];

const INSPECTOR_BINDINGS: [Binding; 9] = bindings::with_probe(MAIN_BINDINGS);

const XYZ: &[&str] = &["x", "y", "z"];
const RGB: &[&str] = &["r", "g", "b"];
const ONE: &[&str] = &["value"];
const TAPS: &[&str] = &["left", "centre", "right"];

/// What `fs_inspect` in inspect.wgsl writes, in task order.
const INSPECTED: &[Value] = &[
    Value { name: "eye-space position", task: None, quantity: Quantity::Position, components: XYZ },
    Value { name: "eye-space normal", task: None, quantity: Quantity::Direction, components: XYZ },
    Value {
        name: "position in the light's view",
        task: Some("shadow-1.1"),
        quantity: Quantity::Position,
        components: XYZ,
    },
    Value {
        name: "light clip position by your eye-to-light matrix",
        task: Some("shadow-2.1"),
        quantity: Quantity::Clip,
        components: &["x", "y", "z", "w"],
    },
    Value {
        name: "light clip position from the vertex shader",
        task: Some("shadow-2.2"),
        quantity: Quantity::Clip,
        components: &["x", "y", "z", "w"],
    },
    Value {
        name: "shadow-map coords",
        task: Some("shadow-2.3"),
        quantity: Quantity::Coords,
        components: &["u", "v", "depth"],
    },
    Value { name: "shadow-map texel", task: None, quantity: Quantity::Index, components: &["x", "y"] },
    Value { name: "depth stored at that texel", task: None, quantity: Quantity::Depth, components: ONE },
    Value { name: "bias", task: None, quantity: Quantity::Setting, components: ONE },
    Value {
        name: "depth compare (shadow_coefficient)",
        task: Some("shadow-2.4"),
        quantity: Quantity::Coefficient,
        components: ONE,
    },
    Value {
        name: "3x3 taps by your shadow_coefficient, top row",
        task: Some("shadow-2.4"),
        quantity: Quantity::Coefficient,
        components: TAPS,
    },
    Value {
        name: "3x3 taps by your shadow_coefficient, middle row",
        task: Some("shadow-2.4"),
        quantity: Quantity::Coefficient,
        components: TAPS,
    },
    Value {
        name: "3x3 taps by your shadow_coefficient, bottom row",
        task: Some("shadow-2.4"),
        quantity: Quantity::Coefficient,
        components: TAPS,
    },
    Value {
        name: "PCF coefficient (shadow_coefficient_pcf)",
        task: Some("shadow-pcf"),
        quantity: Quantity::Coefficient,
        components: ONE,
    },
    Value { name: "shadow coefficient used (P switch)", task: None, quantity: Quantity::Coefficient, components: ONE },
    Value { name: "Phong ambient", task: None, quantity: Quantity::Colour, components: RGB },
    Value { name: "Phong diffuse", task: None, quantity: Quantity::Colour, components: RGB },
    Value { name: "Phong specular", task: None, quantity: Quantity::Colour, components: RGB },
    Value { name: "final colour (shade)", task: Some("shadow-2.5"), quantity: Quantity::Colour, components: RGB },
];

pub const LAB: LabSpec = LabSpec {
    name: "shadow",
    files: &["light.wgsl", "shadow.wgsl"],
    scene: "shadow",
    shadow_pass: Some(Module {
        spec: shadow_map::SPEC,
        sources: &[TYPES, Source::Student("light.wgsl"), shadow_map::DEPTH],
    }),
    main_pass: Module {
        spec: ModuleSpec {
            label: "main",
            entry_points: &[
                (naga::ShaderStage::Vertex, "vs_main"),
                (naga::ShaderStage::Fragment, "fs_main"),
                (naga::ShaderStage::Fragment, "fs_shadow_term"),
            ],
            bindings: &MAIN_BINDINGS,
        },
        // The shadow-term entry point reuses the student's functions, so it comes last.
        sources: &[TYPES, Source::Student("light.wgsl"), Source::Student("shadow.wgsl"), SHADOW_TERM],
    },
    entry_points: ("vs_main", "fs_main"),
    views: &[
        LabView {
            view: View::ShadowTerm,
            draw: Draw::Fragment("fs_shadow_term"),
            shows: "the shadow coefficient alone (1 lit, 0 in shadow); the background and surfaces facing away \
                    from the light, where it cannot change the picture, are not judged",
        },
        LabView {
            view: View::DepthMap,
            draw: Draw::LightDepthMap,
            shows: "the light's depth map, as distance from the light",
        },
    ],
    controls: &[Control::Pcf, Control::DepthMap],
    parameters: &[
        Parameter::ShadowFilter,
        Parameter::ShadowBias,
        Parameter::ShadowMapSize,
        Parameter::LightHeight,
        Parameter::LightOrbit,
    ],
    inspector: Some(Inspector {
        source: Source::Framework {
            path: "crates/render/src/labs/shadow/inspect.wgsl",
            text: include_str!("inspect.wgsl"),
        },
        bindings: &INSPECTOR_BINDINGS,
        values: INSPECTED,
    }),
};
