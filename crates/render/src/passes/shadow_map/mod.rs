//! The shadow-map pass: every shadow caster drawn from the light into a depth texture.
//!
//! Depth only — no colour target, no fragment shader. The vertex shader calls the student's
//! `light_view_matrix` (Task 1.1), so the map is exactly what their light camera sees.

use super::DEPTH_FORMAT;
use super::bindings::{self, Layouts};
use crate::gpu::Gpu;
use crate::mesh::{GpuMesh, Vertex};
use crate::shader::{CheckedModule, Diagnostic, ModuleSpec, Source};

/// What the pass requires of its module: `vs_depth`, binding the light and the object.
pub const SPEC: ModuleSpec = ModuleSpec {
    label: "shadow-map",
    entry_points: &[(naga::ShaderStage::Vertex, "vs_depth")],
    bindings: bindings::SHADOW_PASS,
};

/// The pass's own vertex stage, composed after the lab's files that define the light camera.
pub const DEPTH: Source =
    Source::Framework { path: "crates/render/src/passes/shadow_map/depth.wgsl", text: include_str!("depth.wgsl") };

/// The light's depth map, written by this pass and sampled by the main pass.
pub struct ShadowMap {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pub size: u32,
}

impl ShadowMap {
    pub fn new(device: &wgpu::Device, size: u32) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow map"),
            size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Self { texture, view, size }
    }

    /// Clears the map to the far plane (1.0): what a scene without casters samples.
    pub fn clear(&self, gpu: &Gpu) {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clear shadow map"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        gpu.queue.submit([encoder.finish()]);
    }
}

pub struct ShadowMapPass {
    pipeline: wgpu::RenderPipeline,
    /// A hash of the module's text: what the map drawn with this pass depends on besides the
    /// light and the casters. Edits elsewhere (most of a lab's tasks) leave it, and the map
    /// already drawn, as they were.
    source: u64,
}

impl ShadowMapPass {
    pub fn new(gpu: &Gpu, layouts: &Layouts, checked: &CheckedModule) -> Result<Self, Diagnostic> {
        let module = checked.create(gpu, "shadow-map")?;
        let (pipeline, error) = gpu.scoped(|device| {
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow-map"),
                bind_group_layouts: &[Some(&layouts.light), Some(&layouts.object)],
                immediate_size: 0,
            });
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("shadow-map"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_depth"),
                    compilation_options: Default::default(),
                    buffers: &[Some(Vertex::layout())],
                },
                primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: None,
                multiview_mask: None,
                cache: None,
            })
        });
        match error {
            None => {
                use std::hash::{Hash, Hasher};
                let mut h = std::collections::hash_map::DefaultHasher::new();
                checked.composed.source.hash(&mut h);
                Ok(Self { pipeline, source: h.finish() })
            }
            Some(e) => Err(checked.pipeline_error(&e, "vs_depth")),
        }
    }

    /// What, besides the light and the casters, the maps this pass draws depend on.
    pub fn source(&self) -> u64 {
        self.source
    }

    /// Clears `map` to the far plane and draws the casters into it.
    pub fn encode<'a>(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        map: &ShadowMap,
        light: &wgpu::BindGroup,
        casters: impl Iterator<Item = (&'a GpuMesh, &'a wgpu::BindGroup)>,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shadow-map"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &map.view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, light, &[]);
        for (mesh, object) in casters {
            pass.set_bind_group(1, object, &[]);
            mesh.draw(&mut pass);
        }
    }
}
