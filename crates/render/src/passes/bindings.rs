//! The resources each pass binds, declared once: the same table builds the wgpu bind group
//! layouts and checks the student's declarations (see [`crate::shader::check`]).

use super::uniforms::{
    CameraUniform, DepthViewUniform, LightUniform, ObjectUniform, ShadowParamsUniform, TextureParamsUniform, size_of,
};
use crate::shader::{Binding, BindingKind};

const fn uniform(group: u32, binding: u32, size: u64) -> Binding {
    Binding { group, binding, kind: BindingKind::Uniform { size } }
}

pub const CAMERA: Binding = uniform(0, 0, size_of::<CameraUniform>());
pub const LIGHT: Binding = uniform(0, 1, size_of::<LightUniform>());
pub const SHADOW_PARAMS: Binding = uniform(0, 2, size_of::<ShadowParamsUniform>());
pub const SHADOW_MAP: Binding = Binding { group: 0, binding: 3, kind: BindingKind::DepthAsFloat };
pub const SHADOW_SAMPLER: Binding = Binding { group: 0, binding: 4, kind: BindingKind::Sampler };
pub const SHADOW_COMPARE: Binding = Binding { group: 0, binding: 5, kind: BindingKind::ComparisonSampler };
/// The same map again, as a depth texture for `textureSampleCompareLevel`.
pub const SHADOW_MAP_DEPTH: Binding = Binding { group: 0, binding: 6, kind: BindingKind::DepthTexture };
pub const OBJECT: Binding = uniform(1, 0, size_of::<ObjectUniform>());

/// The shadow lab's main pass: everything.
pub const LIT: &[Binding] =
    &[CAMERA, LIGHT, SHADOW_PARAMS, SHADOW_MAP, SHADOW_SAMPLER, SHADOW_COMPARE, SHADOW_MAP_DEPTH, OBJECT];
/// The environment-mapping lab: the camera, the cube map and its sampler.
pub const ENVIRONMENT: &[Binding] = &[
    CAMERA,
    Binding { group: 0, binding: 1, kind: BindingKind::TextureCube },
    Binding { group: 0, binding: 2, kind: BindingKind::FilteringSampler },
    OBJECT,
];
/// The texture-filtering scene: the camera, the floor texture, its sampler and its repeat.
pub const TEXTURED: &[Binding] = &[
    CAMERA,
    Binding { group: 0, binding: 1, kind: BindingKind::Texture2d },
    Binding { group: 0, binding: 2, kind: BindingKind::FilteringSampler },
    uniform(0, 3, size_of::<TextureParamsUniform>()),
    OBJECT,
];
/// The shadow-map pass: the light and the object, never the map it writes.
pub const SHADOW_PASS: &[Binding] = &[LIGHT, OBJECT];
/// The depth-map debug view.
pub const DEPTH_VIEW: &[Binding] =
    &[Binding { group: 0, binding: 0, kind: BindingKind::DepthAsFloat }, uniform(0, 1, size_of::<DepthViewUniform>())];

/// A bind group layout for the entries of `table` in `group`.
pub fn layout(device: &wgpu::Device, label: &str, table: &[Binding], group: u32) -> wgpu::BindGroupLayout {
    let entries: Vec<_> = table
        .iter()
        .filter(|b| b.group == group)
        .map(|b| wgpu::BindGroupLayoutEntry {
            binding: b.binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: match b.kind {
                BindingKind::Uniform { size } => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size),
                },
                BindingKind::DepthTexture => wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Depth,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                BindingKind::DepthAsFloat => wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                BindingKind::Texture2d | BindingKind::TextureCube => wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: if b.kind == BindingKind::TextureCube {
                        wgpu::TextureViewDimension::Cube
                    } else {
                        wgpu::TextureViewDimension::D2
                    },
                    multisampled: false,
                },
                BindingKind::Sampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                BindingKind::FilteringSampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                BindingKind::ComparisonSampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
            },
            count: None,
        })
        .collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
}

/// The layouts of one lab: group 0 (`frame`) from the lab's main-pass table, and group 1
/// (the object), the same everywhere, so one object bind group serves the shadow-map pass and
/// the main pass.
pub struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub light: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
}

impl Layouts {
    pub fn new(device: &wgpu::Device, main_pass: &[Binding]) -> Self {
        Self {
            frame: layout(device, "frame", main_pass, 0),
            light: layout(device, "shadow-pass light", SHADOW_PASS, 0),
            object: layout(device, "object", main_pass, 1),
        }
    }
}
