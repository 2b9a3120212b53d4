//! The main pass of the shadow lab: the student's `vs_main`/`fs_main` (Tasks 2.2–2.5 and the
//! PCF extra) drawing every object with Phong lighting and the shadow-map lookup.

use super::bindings::{self, Layouts};
use super::{COLOR_FORMAT, DEPTH_FORMAT, types_source};
use crate::gpu::Gpu;
use crate::mesh::{GpuMesh, Vertex};
use crate::shader::{CheckedModule, Diagnostic, ModuleSpec, SourceFile};
use std::collections::HashMap;
use std::sync::Arc;

pub const SPEC: ModuleSpec = ModuleSpec {
    label: "main",
    entry_points: &[
        (naga::ShaderStage::Vertex, "vs_main"),
        (naga::ShaderStage::Fragment, "fs_main"),
        (naga::ShaderStage::Fragment, "fs_shadow_term"),
    ],
    bindings: bindings::LIT,
};

/// The module's files: the shared types, the student's light camera, the student's shader,
/// and the shadow-term entry point that reuses the student's functions.
pub fn sources(light_camera: &Arc<SourceFile>, shader: &Arc<SourceFile>) -> Vec<Arc<SourceFile>> {
    vec![
        types_source(),
        Arc::clone(light_camera),
        Arc::clone(shader),
        SourceFile::framework("crates/render/src/passes/lit/shadow_term.wgsl", include_str!("shadow_term.wgsl")),
    ]
}

/// What the main pass's fragment stage outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Output {
    /// The student's `fs_main`: the lit colour.
    Colour,
    /// `fs_shadow_term`: the shadow coefficient as grey.
    ShadowTerm,
}

impl Output {
    fn entry_point(self) -> &'static str {
        match self {
            Output::Colour => "fs_main",
            Output::ShadowTerm => "fs_shadow_term",
        }
    }
}

pub struct LitPass {
    checked: CheckedModule,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    /// One pipeline per output and sample count, made when first asked for.
    pipelines: HashMap<(Output, u32), wgpu::RenderPipeline>,
}

impl LitPass {
    /// Creates the module and the pipeline for `samples`, so errors surface now.
    pub fn new(gpu: &Gpu, layouts: &Layouts, checked: CheckedModule, samples: u32) -> Result<Self, Diagnostic> {
        let module = checked.create(gpu, "main")?;
        let layout = gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("main"),
            bind_group_layouts: &[Some(&layouts.frame), Some(&layouts.object)],
            immediate_size: 0,
        });
        let mut pass = Self { checked, module, layout, pipelines: HashMap::new() };
        pass.pipeline(gpu, Output::Colour, samples)?;
        Ok(pass)
    }

    pub fn pipeline(&mut self, gpu: &Gpu, output: Output, samples: u32) -> Result<&wgpu::RenderPipeline, Diagnostic> {
        let key = (output, samples);
        if !self.pipelines.contains_key(&key) {
            let (pipeline, error) = gpu.scoped(|device| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some("main"),
                    layout: Some(&self.layout),
                    vertex: wgpu::VertexState {
                        module: &self.module,
                        entry_point: Some("vs_main"),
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
                        entry_point: Some(output.entry_point()),
                        compilation_options: Default::default(),
                        targets: &[Some(COLOR_FORMAT.into())],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            });
            if let Some(e) = error {
                return Err(self.checked.pipeline_error(&e, output.entry_point()));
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
