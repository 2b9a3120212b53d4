//! Offscreen render targets and their readback to the CPU.

use crate::gpu::Gpu;
use crate::passes::{COLOR_FORMAT, DEPTH_FORMAT};

/// The main pass's attachments for one viewport size and sample count.
pub struct Targets {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    /// Single-sampled result: the resolve target with MSAA, the attachment without.
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    multisampled_view: Option<wgpu::TextureView>,
    /// Single-sampled targets keep the depth for readback ([`read_depth32`]).
    pub depth: wgpu::Texture,
    pub depth_view: wgpu::TextureView,
}

impl Targets {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Self {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label: &str, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            "color",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let multisampled_view = (samples > 1).then(|| {
            texture("color (multisampled)", COLOR_FORMAT, samples, wgpu::TextureUsages::RENDER_ATTACHMENT)
                .create_view(&Default::default())
        });
        let depth_usage = match samples {
            1 => wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            _ => wgpu::TextureUsages::RENDER_ATTACHMENT,
        };
        let depth = texture("depth", DEPTH_FORMAT, samples, depth_usage);
        Self {
            width,
            height,
            samples,
            color_view: color.create_view(&Default::default()),
            color,
            multisampled_view,
            depth_view: depth.create_view(&Default::default()),
            depth,
        }
    }

    /// A render pass into these targets, cleared to `clear`.
    pub fn begin_pass<'e>(
        &self,
        encoder: &'e mut wgpu::CommandEncoder,
        clear: [f64; 3],
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> wgpu::RenderPass<'e> {
        let (view, resolve_target) = match &self.multisampled_view {
            Some(ms) => (ms, Some(&self.color_view)),
            None => (&self.color_view, None),
        };
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("main"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r: clear[0], g: clear[1], b: clear[2], a: 1.0 }),
                    // The multisampled texture is only needed until it is resolved.
                    store: if resolve_target.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                // Kept where it can be read back.
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: if self.samples == 1 { wgpu::StoreOp::Store } else { wgpu::StoreOp::Discard },
                }),
                stencil_ops: None,
            }),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ReadbackError {
    #[error("reading the image back failed: {0}")]
    Map(String),
}

/// Which part of a texture to read.
#[derive(Clone, Copy, Debug, Default)]
pub struct Subresource {
    pub level: u32,
    pub layer: u32,
}

/// Copies one level of one layer of a single-sampled texture (or its depth aspect) to the
/// CPU and hands `row` each row of texels, top first, straight from the mapped buffer.
fn read_texture_rows(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    at: Subresource,
    aspect: wgpu::TextureAspect,
    bytes_per_texel: u32,
    mut row_texels: impl FnMut(u32, &[u8]),
) -> Result<(), ReadbackError> {
    let (width, height) = ((texture.width() >> at.level).max(1), (texture.height() >> at.level).max(1));
    let row = width * bytes_per_texel;
    let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: at.level,
            origin: wgpu::Origin3d { x: 0, y: 0, z: at.layer },
            aspect,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    gpu.queue.submit([encoder.finish()]);

    map_and_read(gpu, &buffer, |data| {
        for r in 0..height {
            let start = (r * padded) as usize;
            row_texels(r, &data[start..start + row as usize]);
        }
    })
}

/// Maps a `MAP_READ` buffer once the queue's work is done and hands `read` its bytes.
fn map_and_read<T>(gpu: &Gpu, buffer: &wgpu::Buffer, read: impl FnOnce(&[u8]) -> T) -> Result<T, ReadbackError> {
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        let _ = sender.send(result);
    });
    gpu.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| ReadbackError::Map(e.to_string()))?;
    receiver.recv().map_err(|e| ReadbackError::Map(e.to_string()))?.map_err(|e| ReadbackError::Map(e.to_string()))?;
    let data = slice.get_mapped_range().map_err(|e| ReadbackError::Map(e.to_string()))?;
    let out = read(&data);
    drop(data);
    buffer.unmap();
    Ok(out)
}

/// [`read_texture_rows`] into one buffer, rows unpadded.
fn read_texture(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    at: Subresource,
    aspect: wgpu::TextureAspect,
    bytes_per_texel: u32,
) -> Result<Vec<u8>, ReadbackError> {
    let mut out = Vec::new();
    read_texture_rows(gpu, texture, at, aspect, bytes_per_texel, |_, row| out.extend_from_slice(row))?;
    Ok(out)
}

/// RGBA as f32 from an `Rgba16Float` texture. Converted a slice at a time (with the CPU's
/// half-float instructions where it has them): per value, the conversion cost as much as the
/// copy from the GPU.
pub fn read_rgba16f(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<[f32; 4]>, ReadbackError> {
    use half::slice::{HalfBitsSliceExt as _, HalfFloatSliceExt as _};
    let width = texture.width() as usize;
    let mut pixels = vec![[0.0f32; 4]; width * texture.height() as usize];
    let mut bits = vec![0u16; width * 4];
    read_texture_rows(gpu, texture, Subresource::default(), wgpu::TextureAspect::All, 8, |r, row| {
        // Little-endian half floats; copied out, since a mapped row need not be 2-aligned.
        for (b, pair) in bits.iter_mut().zip(row.chunks_exact(2)) {
            *b = u16::from_le_bytes([pair[0], pair[1]]);
        }
        let out = &mut pixels[r as usize * width..(r as usize + 1) * width];
        bits.reinterpret_cast::<half::f16>().convert_to_f32_slice(bytemuck::cast_slice_mut(out));
    })?;
    Ok(pixels)
}

/// Depth values from a `Depth32Float` texture.
pub fn read_depth32(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<f32>, ReadbackError> {
    let bytes = read_texture(gpu, texture, Subresource::default(), wgpu::TextureAspect::DepthOnly, 4)?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// RGBA8 texels of one level and layer of an `Rgba8Unorm` texture.
pub fn read_rgba8(gpu: &Gpu, texture: &wgpu::Texture, at: Subresource) -> Result<Vec<u8>, ReadbackError> {
    read_texture(gpu, texture, at, wgpu::TextureAspect::All, 4)
}

/// The bytes of a buffer (made with `COPY_SRC`), once the work queued before has run.
pub fn read_buffer(gpu: &Gpu, source: &wgpu::Buffer) -> Result<Vec<u8>, ReadbackError> {
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: source.size(),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(source, 0, &buffer, 0, source.size());
    gpu.queue.submit([encoder.finish()]);
    map_and_read(gpu, &buffer, |data| data.to_vec())
}
