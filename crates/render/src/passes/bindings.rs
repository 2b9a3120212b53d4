//! The resources each pass binds, declared once: the same table builds the wgpu bind group
//! layouts and checks the student's declarations (see [`crate::shader::check`]).

use super::uniforms::{
    CameraUniform, DepthViewUniform, LightUniform, ObjectUniform, PROBE_BYTES, ShadowParamsUniform,
    TextureParamsUniform, size_of,
};
use crate::shader::{Binding, BindingKind, Resource};

/// A slot of a lab's own table.
pub const fn slot(group: u32, binding: u32, kind: BindingKind, resource: Resource) -> Binding {
    Binding { group, binding, kind, resource }
}

pub const fn uniform(group: u32, binding: u32, size: u64, resource: Resource) -> Binding {
    slot(group, binding, BindingKind::Uniform { size }, resource)
}

pub const CAMERA: Binding = uniform(0, 0, size_of::<CameraUniform>(), Resource::Camera);
pub const LIGHT: Binding = uniform(0, 1, size_of::<LightUniform>(), Resource::Light);
pub const SHADOW_PARAMS: Binding = uniform(0, 2, size_of::<ShadowParamsUniform>(), Resource::ShadowParams);
pub const SHADOW_MAP: Binding = slot(0, 3, BindingKind::DepthAsFloat, Resource::ShadowMap);
pub const SHADOW_SAMPLER: Binding = slot(0, 4, BindingKind::Sampler, Resource::ShadowSampler);
pub const SHADOW_COMPARE: Binding = slot(0, 5, BindingKind::ComparisonSampler, Resource::ShadowCompare);
/// The same map again, as a depth texture for `textureSampleCompareLevel`.
pub const SHADOW_MAP_DEPTH: Binding = slot(0, 6, BindingKind::DepthTexture, Resource::ShadowMap);
pub const OBJECT: Binding = uniform(1, 0, size_of::<ObjectUniform>(), Resource::Object);
pub const TEXTURE_2D: Binding = slot(0, 1, BindingKind::Texture2d, Resource::Texture);
pub const TEXTURE_CUBE: Binding = slot(0, 1, BindingKind::TextureCube, Resource::Texture);
pub const TEXTURE_SAMPLER: Binding = slot(0, 2, BindingKind::FilteringSampler, Resource::TextureSampler);
pub const TEXTURE_PARAMS: Binding = uniform(0, 3, size_of::<TextureParamsUniform>(), Resource::TextureParams);

/// The pixel inspector's buffer, in a group of its own so the main pass's groups stay as they are.
pub const PROBE: Binding = slot(2, 0, BindingKind::Storage { size: PROBE_BYTES }, Resource::Probe);

/// A main pass's table with the inspector's buffer added: what the inspector's module binds.
/// `M` must be `N + 1`.
pub const fn with_probe<const N: usize, const M: usize>(table: [Binding; N]) -> [Binding; M] {
    assert!(M == N + 1, "the inspector's table is the main pass's and one more slot");
    let mut out = [PROBE; M];
    let mut i = 0;
    while i < N {
        out[i] = table[i];
        i += 1;
    }
    out
}

/// The shadow-map pass: the light and the object, never the map it writes.
pub const SHADOW_PASS: &[Binding] = &[LIGHT, OBJECT];
/// The depth-map debug view.
pub const DEPTH_VIEW: &[Binding] = &[
    slot(0, 0, BindingKind::DepthAsFloat, Resource::ShadowMap),
    uniform(0, 1, size_of::<DepthViewUniform>(), Resource::DepthViewParams),
];

/// The entries of `table` in `group`, each filled by `fill` from its resource and the kind of
/// slot it fills (the shadow map fills a depth slot and a float one with different views); the
/// first resource `fill` does not have is the error.
pub fn entries<'a>(
    table: &[Binding],
    group: u32,
    fill: impl Fn(Resource, BindingKind) -> Option<wgpu::BindingResource<'a>>,
) -> Result<Vec<wgpu::BindGroupEntry<'a>>, Resource> {
    table
        .iter()
        .filter(|b| b.group == group)
        .map(|b| Ok(wgpu::BindGroupEntry { binding: b.binding, resource: fill(b.resource, b.kind).ok_or(b.resource)? }))
        .collect()
}

/// A bind group layout for the entries of `table` in `group`.
pub fn layout(device: &wgpu::Device, label: &str, table: &[Binding], group: u32) -> wgpu::BindGroupLayout {
    let entries: Vec<_> = table
        .iter()
        .filter(|b| b.group == group)
        .map(|b| wgpu::BindGroupLayoutEntry {
            binding: b.binding,
            // WebGPU lets no vertex shader write a buffer.
            visibility: match b.kind {
                BindingKind::Storage { .. } => wgpu::ShaderStages::FRAGMENT,
                _ => wgpu::ShaderStages::VERTEX_FRAGMENT,
            },
            ty: match b.kind {
                BindingKind::Uniform { size } => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size),
                },
                BindingKind::Storage { size } => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: false },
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
    /// The main pass's table, which the frame bind group is filled from.
    pub main_pass: &'static [Binding],
    pub frame: wgpu::BindGroupLayout,
    pub light: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
}

impl Layouts {
    pub fn new(device: &wgpu::Device, main_pass: &'static [Binding]) -> Self {
        Self {
            main_pass,
            frame: layout(device, "frame", main_pass, 0),
            light: layout(device, "shadow-pass light", SHADOW_PASS, 0),
            object: layout(device, "object", main_pass, 1),
        }
    }
}
