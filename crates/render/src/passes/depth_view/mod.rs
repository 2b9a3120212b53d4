//! Debug view of the light's depth map, drawn over the whole viewport: how a student checks
//! Task 1.1, and what the grader compares for it.

use super::ColourTarget;
use super::bindings;
use super::uniforms::DepthViewUniform;
use crate::gpu::Gpu;
use crate::shader::{self, Diagnostic, ModuleSpec, Resource, SourceFile};
use std::collections::HashMap;
use wgpu::util::DeviceExt;

pub const SPEC: ModuleSpec = ModuleSpec {
    label: "depth-map view",
    entry_points: &[(naga::ShaderStage::Vertex, "vs_fullscreen"), (naga::ShaderStage::Fragment, "fs_depth_view")],
    bindings: bindings::DEPTH_VIEW,
};

pub struct DepthViewPass {
    module: wgpu::ShaderModule,
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    /// What the pipelines draw into: the renderer's colour target.
    colour: ColourTarget,
    pipelines: HashMap<u32, wgpu::RenderPipeline>,
}

impl DepthViewPass {
    /// The pass's WGSL is the renderer's own, so a failure here is a bug, reported all the same.
    pub fn new(gpu: &Gpu, colour: ColourTarget) -> Result<Self, Vec<Diagnostic>> {
        let source = SourceFile::framework(
            "crates/render/src/passes/depth_view/depth_view.wgsl",
            include_str!("depth_view.wgsl"),
        );
        let checked = shader::check(&[super::fullscreen_source(), source], &SPEC)?;
        let module = checked.create(gpu, "depth-map view").map_err(|d| vec![d])?;
        let layout = bindings::layout(&gpu.device, "depth-map view", bindings::DEPTH_VIEW, 0);
        let pipeline_layout = gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("depth-map view"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        Ok(Self { module, layout, pipeline_layout, colour, pipelines: HashMap::new() })
    }

    fn pipeline(&mut self, device: &wgpu::Device, samples: u32) -> &wgpu::RenderPipeline {
        self.pipelines.entry(samples).or_insert_with(|| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("depth-map view"),
                layout: Some(&self.pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &self.module,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: super::DEPTH_FORMAT,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::Always),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
                fragment: Some(wgpu::FragmentState {
                    module: &self.module,
                    entry_point: Some("fs_depth_view"),
                    compilation_options: Default::default(),
                    targets: &[Some(self.colour.format().into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }

    /// Draws `map`, the depth texture of a light camera with these near and far planes, into
    /// a viewport of the given aspect ratio.
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        pass: &mut wgpu::RenderPass<'_>,
        samples: u32,
        map: &wgpu::TextureView,
        params: DepthViewUniform,
    ) {
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("depth-map view"),
            contents: bytemuck::bytes_of(&params),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let entries = bindings::entries(bindings::DEPTH_VIEW, 0, |resource, _| match resource {
            Resource::ShadowMap => Some(wgpu::BindingResource::TextureView(map)),
            Resource::DepthViewParams => Some(params.as_entire_binding()),
            _ => None,
        })
        .expect("DEPTH_VIEW binds the map and the parameters");
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("depth-map view"),
            layout: &self.layout,
            entries: &entries,
        });
        pass.set_pipeline(self.pipeline(device, samples));
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
