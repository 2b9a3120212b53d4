//! The pixel inspector's pass: the scene drawn twice with a lab's inspector module, scissored
//! to one pixel, so the lab's task functions run on the fragment the picture shows there and
//! write what they computed to a small buffer (see `probe.wgsl`).
//!
//! It runs the student's own functions, as composed for the main pass, on the fragment's own
//! interpolated inputs: what it reports is what their shader computed at that pixel.

use super::ColourTarget;
use super::bindings::{self, Layouts};
use super::uniforms::{PROBE_BYTES, PROBE_HEADER_BYTES as HEADER_BYTES};
use crate::gpu::Gpu;
use crate::mesh::{GpuMesh, Vertex};
use crate::shader::{CheckedModule, Diagnostic, Source};
use crate::target::{Readback, ReadbackError};

/// The buffer's framework file, composed after a lab's main-pass sources and before the lab's
/// own inspector file.
pub const PROBE: Source =
    Source::Framework { path: "crates/render/src/passes/inspect/probe.wgsl", text: include_str!("probe.wgsl") };

/// The fragment entry points of an inspector module: the nearest depth, then the values.
pub const DEPTH_ENTRY: &str = "fs_inspector_depth";
pub const VALUES_ENTRY: &str = "fs_inspect";

pub struct InspectPass {
    depth: wgpu::RenderPipeline,
    values: wgpu::RenderPipeline,
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl InspectPass {
    /// The pass drawing into the renderer's `colour` target (its picture is not read).
    pub fn new(
        gpu: &Gpu,
        layouts: &Layouts,
        checked: &CheckedModule,
        vertex_entry: &str,
        colour: ColourTarget,
    ) -> Result<Self, Diagnostic> {
        let module = checked.create(gpu, "inspector")?;
        let device = &gpu.device;
        let probe_layout = bindings::layout(device, "inspector", &[bindings::PROBE], 2);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("inspector"),
            bind_group_layouts: &[Some(&layouts.frame), Some(&layouts.object), Some(&probe_layout)],
            immediate_size: 0,
        });
        let pipeline = |entry: &str| {
            let (pipeline, error) = gpu.scoped(|device| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(entry),
                    layout: Some(&layout),
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some(vertex_entry),
                        compilation_options: Default::default(),
                        buffers: &[Some(Vertex::layout())],
                    },
                    // As the main pass culls; no depth test (the shader picks the nearest).
                    primitive: wgpu::PrimitiveState { cull_mode: Some(wgpu::Face::Back), ..Default::default() },
                    depth_stencil: None,
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some(entry),
                        compilation_options: Default::default(),
                        targets: &[Some(colour.format().into())],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            });
            match error {
                Some(e) => Err(checked.pipeline_error(&e, entry)),
                None => Ok(pipeline),
            }
        };
        let (depth, values) = (pipeline(DEPTH_ENTRY)?, pipeline(VALUES_ENTRY)?);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("inspector"),
            size: PROBE_BYTES,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("inspector"),
            layout: &probe_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
        });
        Ok(Self { depth, values, buffer, bind_group })
    }

    /// Resets the buffer for `pixel` and encodes both draws into `target` (any single-sampled
    /// colour target of the frame's size; what is drawn into it is of no use).
    pub fn encode<'a>(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        pixel: [u32; 2],
        frame: &wgpu::BindGroup,
        objects: &[(&'a GpuMesh, &'a wgpu::BindGroup)],
    ) {
        let mut header = vec![0u8; PROBE_BYTES as usize];
        let words = [pixel[0], pixel[1], u32::MAX, 0];
        header[..HEADER_BYTES as usize].copy_from_slice(bytemuck::cast_slice(&words));
        gpu.queue.write_buffer(&self.buffer, 0, &header);
        for pipeline in [&self.depth, &self.values] {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("inspector"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Discard },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_scissor_rect(pixel[0], pixel[1], 1, 1);
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, frame, &[]);
            pass.set_bind_group(2, &self.bind_group, &[]);
            for (mesh, object) in objects {
                pass.set_bind_group(1, *object, &[]);
                mesh.draw(&mut pass);
            }
        }
    }

    /// Starts copying back the values written by the last [`InspectPass::encode`].
    pub fn read_later(&self, gpu: &Gpu) -> Result<Readback, ReadbackError> {
        Readback::of_buffer(gpu, &self.buffer)
    }
}

/// The values in a copy of the probe buffer: `None` when no surface covers the pixel.
pub fn values(bytes: &[u8]) -> Option<Vec<[f32; 4]>> {
    let words: Vec<u32> = bytemuck::pod_collect_to_vec(bytes);
    if words[3] == 0 {
        return None;
    }
    let values: &[f32] = bytemuck::cast_slice(&words[4..]);
    Some(values.chunks_exact(4).map(|v| [v[0], v[1], v[2], v[3]]).collect())
}
