//! The shadow-map pass: every shadow caster drawn from the light into a depth texture.
//!
//! Depth only — no colour target, no fragment shader — where the backend can read a depth
//! texture as a float. On WebGL2 it cannot (the reads give nothing, wgpu issue 4524), so on GL
//! the pass also writes each fragment's depth into an `R32Float` copy, which the lab's float
//! reads of the map and its readback take; comparisons keep the depth texture. The vertex shader
//! calls the student's `light_view_matrix` (Task 1.1), so the map is exactly what their light
//! camera sees.

use super::DEPTH_FORMAT;
use super::bindings::{self, Layouts};
use crate::gpu::Gpu;
use crate::mesh::{GpuMesh, Vertex};
use crate::shader::{BindingKind, CheckedModule, Diagnostic, ModuleSpec, Source};
use crate::target::{self, ReadbackError};

/// What the pass requires of its module: `vs_depth` and `fs_depth` (drawn on GL only),
/// binding the light and the object.
pub const SPEC: ModuleSpec = ModuleSpec {
    label: "shadow-map",
    entry_points: &[(naga::ShaderStage::Vertex, "vs_depth"), (naga::ShaderStage::Fragment, "fs_depth")],
    bindings: bindings::SHADOW_PASS,
};

/// The format of the map's float copy.
const COPY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
const COPY_TARGET: &[Option<wgpu::ColorTargetState>] =
    &[Some(wgpu::ColorTargetState { format: COPY_FORMAT, blend: None, write_mask: wgpu::ColorWrites::ALL })];

/// Whether the map takes its float copy on `gpu`: on GL where the device can draw into an
/// `R32Float` texture (WebGL2 with `EXT_color_buffer_float`). A desktop GL device that wgpu
/// gives no float targets reads its depth textures as floats itself (llvmpipe does).
fn needs_copy(gpu: &Gpu) -> bool {
    let renderable = gpu.adapter.get_texture_format_features(COPY_FORMAT).allowed_usages;
    gpu.adapter.get_info().backend == wgpu::Backend::Gl && renderable.contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
}

/// The pass's own vertex stage, composed after the lab's files that define the light camera.
pub const DEPTH: Source =
    Source::Framework { path: "crates/render/src/passes/shadow_map/depth.wgsl", text: include_str!("depth.wgsl") };

/// The light's depth map, written by this pass and sampled by the main pass.
pub struct ShadowMap {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    /// The depth as a float colour texture, on GL (see the module's note).
    copy: Option<(wgpu::Texture, wgpu::TextureView)>,
    pub size: u32,
}

impl ShadowMap {
    pub fn new(gpu: &Gpu, size: u32) -> Self {
        let texture = |label, format| {
            gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            })
        };
        let view = |t: &wgpu::Texture| t.create_view(&wgpu::TextureViewDescriptor::default());
        let depth = texture("shadow map", DEPTH_FORMAT);
        let copy = needs_copy(gpu).then(|| {
            let copy = texture("shadow map as floats", COPY_FORMAT);
            let copy_view = view(&copy);
            (copy, copy_view)
        });
        Self { view: view(&depth), texture: depth, copy, size }
    }

    /// The view that fills a slot of `kind`: the depth texture for comparisons, and for the
    /// float reads the float copy where there is one.
    pub fn view_for(&self, kind: BindingKind) -> &wgpu::TextureView {
        match (&self.copy, kind) {
            (Some((_, copy)), BindingKind::DepthAsFloat) => copy,
            _ => &self.view,
        }
    }

    /// The map's depths, row by row.
    pub fn read(&self, gpu: &Gpu) -> Result<Vec<f32>, ReadbackError> {
        match &self.copy {
            Some((copy, _)) => target::read_r32f(gpu, copy),
            None => target::read_depth32(gpu, &self.texture),
        }
    }

    /// The pass's colour attachments: the float copy's, cleared to the far plane like the
    /// depth, where there is one; else none.
    fn colour_attachments(&self) -> Vec<Option<wgpu::RenderPassColorAttachment<'_>>> {
        let copy = self.copy.as_ref().map(|(_, view)| wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::WHITE), store: wgpu::StoreOp::Store },
        });
        copy.into_iter().map(Some).collect()
    }

    /// Clears the map to the far plane (1.0): what a scene without casters samples.
    pub fn clear(&self, gpu: &Gpu) {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clear shadow map"),
            color_attachments: &self.colour_attachments(),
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
                fragment: needs_copy(gpu).then(|| wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_depth"),
                    compilation_options: Default::default(),
                    targets: COPY_TARGET,
                }),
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
            color_attachments: &map.colour_attachments(),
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
