//! Shadow mapping: Task 1.1 (the light's camera, in `light.wgsl`), Tasks 2.1–2.5 and the PCF
//! extra (the lit shader with the shadow-map lookup, in `shadow.wgsl`).
//!
//! Two passes: the casters drawn from the light into its depth map with the student's light
//! camera, then the scene from the camera with Phong lighting and the shadow term.

use super::{Control, Draw, LabSpec, LabView, Module};
use crate::passes::{TYPES, bindings, shadow_map};
use crate::shader::{ModuleSpec, Source};
use crate::view::View;

/// What the shadow-term view shows where the surface faces away from the light (keep in step
/// with `DONT_CARE` in shadow_term.wgsl).
pub const DONT_CARE: [f32; 3] = [0.25, 0.25, 1.0];

const SHADOW_TERM: Source = Source::Framework {
    path: "crates/render/src/labs/shadow/shadow_term.wgsl",
    text: include_str!("shadow_term.wgsl"),
};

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
            bindings: &[
                bindings::CAMERA,
                bindings::LIGHT,
                bindings::SHADOW_PARAMS,
                bindings::SHADOW_MAP,
                bindings::SHADOW_SAMPLER,
                bindings::SHADOW_COMPARE,
                bindings::SHADOW_MAP_DEPTH,
                bindings::OBJECT,
            ],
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
};
