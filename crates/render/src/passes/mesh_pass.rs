//! A pass that draws the scene's meshes with one shader module into the main targets: the
//! shadow lab's lit pass, the environment lab's pass and the filtering scene's textured pass
//! are all this, with different modules and bind groups.

use super::bindings::Layouts;
use super::{ColourTarget, DEPTH_FORMAT};
use crate::gpu::Gpu;
use crate::mesh::{GpuMesh, Vertex};
use crate::shader::{CheckedModule, Diagnostic};
use std::collections::HashMap;

pub struct MeshPass {
    label: &'static str,
    vertex_entry: &'static str,
    checked: CheckedModule,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    /// What the pipelines draw into.
    colour: ColourTarget,
    /// One pipeline per fragment entry point and sample count, made when first asked for.
    pipelines: HashMap<(&'static str, u32), wgpu::RenderPipeline>,
}

impl MeshPass {
    /// Creates the module and the pipeline for `fragment_entry` at `samples`, so that errors
    /// surface now rather than at the first frame.
    pub fn new(
        gpu: &Gpu,
        layouts: &Layouts,
        checked: CheckedModule,
        label: &'static str,
        (vertex_entry, fragment_entry): (&'static str, &'static str),
        samples: u32,
        colour: ColourTarget,
    ) -> Result<Self, Diagnostic> {
        let module = checked.create(gpu, label)?;
        let layout = gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(&layouts.frame), Some(&layouts.object)],
            immediate_size: 0,
        });
        let mut pass = Self { label, vertex_entry, checked, module, layout, colour, pipelines: HashMap::new() };
        pass.pipeline(gpu, fragment_entry, samples)?;
        Ok(pass)
    }

    pub fn pipeline(
        &mut self,
        gpu: &Gpu,
        fragment_entry: &'static str,
        samples: u32,
    ) -> Result<&wgpu::RenderPipeline, Diagnostic> {
        let key = (fragment_entry, samples);
        if !self.pipelines.contains_key(&key) {
            let (pipeline, error) = gpu.scoped(|device| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(self.label),
                    layout: Some(&self.layout),
                    vertex: wgpu::VertexState {
                        module: &self.module,
                        entry_point: Some(self.vertex_entry),
                        compilation_options: Default::default(),
                        buffers: &[Some(Vertex::layout())],
                    },
                    primitive: wgpu::PrimitiveState { cull_mode: Some(wgpu::Face::Back), ..Default::default() },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(true),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
                    fragment: Some(wgpu::FragmentState {
                        module: &self.module,
                        entry_point: Some(fragment_entry),
                        compilation_options: Default::default(),
                        targets: &[Some(self.colour.format().into())],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            });
            if let Some(e) = error {
                return Err(self.checked.pipeline_error(&e, fragment_entry));
            }
            self.pipelines.insert(key, pipeline);
        }
        Ok(&self.pipelines[&key])
    }

    pub fn encode<'a>(
        pipeline: &wgpu::RenderPipeline,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &wgpu::BindGroup,
        objects: impl Iterator<Item = (&'a GpuMesh, &'a wgpu::BindGroup)>,
    ) {
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, frame, &[]);
        for (mesh, object) in objects {
            pass.set_bind_group(1, object, &[]);
            mesh.draw(pass);
        }
    }
}
