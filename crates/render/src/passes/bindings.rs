//! The resources each pass binds, declared once: the same table builds the wgpu bind group
//! layouts and checks the student's declarations (see [`crate::shader::check`]).

use super::uniforms::{CameraUniform, DepthViewUniform, LightUniform, ObjectUniform, ShadowParamsUniform, size_of};
use crate::shader::{Binding, BindingKind};

const fn uniform(group: u32, binding: u32, size: u64) -> Binding {
    Binding { group, binding, kind: BindingKind::Uniform { size } }
}

pub const CAMERA: Binding = uniform(0, 0, size_of::<CameraUniform>());
pub const LIGHT: Binding = uniform(0, 1, size_of::<LightUniform>());
pub const SHADOW_PARAMS: Binding = uniform(0, 2, size_of::<ShadowParamsUniform>());
pub const SHADOW_MAP: Binding = Binding { group: 0, binding: 3, kind: BindingKind::DepthTexture };
pub const SHADOW_SAMPLER: Binding = Binding { group: 0, binding: 4, kind: BindingKind::Sampler };
pub const SHADOW_COMPARE: Binding = Binding { group: 0, binding: 5, kind: BindingKind::ComparisonSampler };
pub const OBJECT: Binding = uniform(1, 0, size_of::<ObjectUniform>());

/// The main pass: everything.
pub const LIT: &[Binding] = &[CAMERA, LIGHT, SHADOW_PARAMS, SHADOW_MAP, SHADOW_SAMPLER, SHADOW_COMPARE, OBJECT];
/// The shadow-map pass: the light and the object, never the map it writes.
pub const SHADOW_PASS: &[Binding] = &[LIGHT, OBJECT];
/// The depth-map debug view.
pub const DEPTH_VIEW: &[Binding] =
    &[Binding { group: 0, binding: 0, kind: BindingKind::DepthTexture }, uniform(0, 1, size_of::<DepthViewUniform>())];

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
                BindingKind::Sampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                BindingKind::ComparisonSampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
            },
            count: None,
        })
        .collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
}

/// The layouts shared between passes: group 1 (the object) is the same everywhere, so one
/// object bind group serves the shadow-map pass and the main pass.
pub struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub light: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Self {
        Self {
            frame: layout(device, "frame", LIT, 0),
            light: layout(device, "shadow-pass light", SHADOW_PASS, 0),
            object: layout(device, "object", LIT, 1),
        }
    }
}
