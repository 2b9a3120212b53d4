//! Mip generation: WebGPU has no `generateMipmap`, so each level is rendered from the one
//! above with a box filter, face by face for cube maps. Run only for textures a scene samples
//! with mipmaps.

use crate::gpu::Gpu;
use crate::shader::{self, Binding, BindingKind, Diagnostic, ModuleSpec, SourceFile};

const BINDINGS: &[Binding] = &[
    Binding { group: 0, binding: 0, kind: BindingKind::Texture2d },
    Binding { group: 0, binding: 1, kind: BindingKind::FilteringSampler },
];

const SPEC: ModuleSpec = ModuleSpec {
    label: "mipmap",
    entry_points: &[(naga::ShaderStage::Vertex, "vs_fullscreen"), (naga::ShaderStage::Fragment, "fs_downsample")],
    bindings: BINDINGS,
};

pub struct MipGenerator {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    format: wgpu::TextureFormat,
}

impl MipGenerator {
    pub fn new(gpu: &Gpu, format: wgpu::TextureFormat) -> Result<Self, Vec<Diagnostic>> {
        let source =
            SourceFile::framework("crates/render/src/passes/mipmap/downsample.wgsl", include_str!("downsample.wgsl"));
        let checked = shader::check(&[super::fullscreen_source(), source], &SPEC)?;
        let module = checked.create(gpu, "mipmap").map_err(|d| vec![d])?;
        let layout = super::bindings::layout(&gpu.device, "mipmap", BINDINGS, 0);
        let pipeline_layout = gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mipmap"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = gpu.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("mipmap"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_downsample"),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("mipmap"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Ok(Self { pipeline, layout, sampler, format })
    }

    /// Fills levels 1.. of every layer of `texture` from level 0.
    pub fn generate(&self, gpu: &Gpu, texture: &wgpu::Texture) {
        assert_eq!(texture.format(), self.format, "the generator was made for another format");
        let mut encoder = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("mipmap") });
        for layer in 0..texture.depth_or_array_layers() {
            let view = |level: u32| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some("mip level"),
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_mip_level: level,
                    mip_level_count: Some(1),
                    base_array_layer: layer,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            };
            for level in 1..texture.mip_level_count() {
                let (source, target) = (view(level - 1), view(level));
                let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("mipmap"),
                    layout: &self.layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&source) },
                        wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.sampler) },
                    ],
                });
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("mipmap"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &target,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                pass.draw(0..3, 0..1);
            }
        }
        gpu.queue.submit([encoder.finish()]);
    }
}
