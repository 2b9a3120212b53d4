//! Offscreen render targets and their readback to the CPU.

use crate::FloatImage;
use crate::gpu::Gpu;
use crate::passes::{ColourTarget, DEPTH_FORMAT};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

/// The main pass's attachments for one viewport size and sample count.
pub struct Targets {
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    pub colour: ColourTarget,
    /// Single-sampled result: the resolve target with MSAA, the attachment without.
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    multisampled_view: Option<wgpu::TextureView>,
    /// Single-sampled targets keep the depth for readback ([`read_depth32`]).
    pub depth: wgpu::Texture,
    pub depth_view: wgpu::TextureView,
}

impl Targets {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32, colour: ColourTarget) -> Self {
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
            colour.format(),
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let multisampled_view = (samples > 1).then(|| {
            texture("color (multisampled)", colour.format(), samples, wgpu::TextureUsages::RENDER_ATTACHMENT)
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
            colour,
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

/// A copy of one level of one layer of a single-sampled texture (or its depth aspect) on its
/// way to the CPU. Made in one call and read in another, so a caller that must not block (a
/// browser's event loop, where a map completes only once control returns to it) can ask
/// [`Readback::is_ready`] each frame, and one that may block calls [`Readback::wait`].
pub struct Readback {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    /// Bytes of a row in the buffer, padded to wgpu's copy alignment.
    padded: u32,
    /// Bytes of a row of texels.
    row: u32,
    mapped: Arc<Mapped>,
}

/// The map's outcome, set by its callback, which runs in whichever thread's poll of the
/// device saw the copy finish: not necessarily the one waiting for it.
#[derive(Default)]
struct Mapped {
    result: Mutex<Option<Result<(), wgpu::BufferAsyncError>>>,
    arrived: Condvar,
}

impl Mapped {
    fn lock(&self) -> MutexGuard<'_, Option<Result<(), wgpu::BufferAsyncError>>> {
        self.result.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The callback's side: the outcome, and a wake-up for whoever waits.
    fn deliver(&self, result: Result<(), wgpu::BufferAsyncError>) {
        *self.lock() = Some(result);
        self.arrived.notify_all();
    }

    /// Blocks until the outcome is delivered. `until_idle` waits for the device to finish its
    /// work (natively a poll that waits), `poll` looks once without waiting.
    ///
    /// The device being idle is not enough: when threads share a device, another thread's
    /// poll may have seen this copy finish and not yet run its callback, so this also waits
    /// for the callback, polling again now and then in case nobody else is.
    fn wait(
        &self,
        until_idle: impl FnOnce() -> Result<(), ReadbackError>,
        mut poll: impl FnMut() -> Result<(), ReadbackError>,
    ) -> Result<(), ReadbackError> {
        if self.lock().is_none() {
            until_idle()?;
        }
        let mut result = self.lock();
        while result.is_none() {
            (result, _) =
                self.arrived.wait_timeout(result, Duration::from_millis(20)).unwrap_or_else(PoisonError::into_inner);
            if result.is_none() {
                drop(result);
                poll()?;
                result = self.lock();
            }
        }
        Ok(())
    }
}

impl Readback {
    /// Queues the copy of `texture`'s subresource `at` after the work already submitted, and
    /// asks for the buffer to be mapped once it is done.
    pub fn start(
        gpu: &Gpu,
        texture: &wgpu::Texture,
        at: Subresource,
        aspect: wgpu::TextureAspect,
        bytes_per_texel: u32,
    ) -> Self {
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
        Self::map(buffer, width, height, padded, row)
    }

    /// Asks for `buffer` (filled by work already submitted) to be mapped.
    fn map(buffer: wgpu::Buffer, width: u32, height: u32, padded: u32, row: u32) -> Self {
        let mapped = Arc::new(Mapped::default());
        let sink = Arc::clone(&mapped);
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |result| sink.deliver(result));
        Self { buffer, width, height, padded, row, mapped }
    }

    /// Whether the copy has arrived (or failed), without waiting: natively the device is
    /// polled once; in a browser the map completes in the event loop.
    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        if !self.arrived() {
            #[cfg(not(target_arch = "wasm32"))]
            let _ = gpu.device.poll(wgpu::PollType::Poll);
            #[cfg(target_arch = "wasm32")]
            let _ = gpu;
        }
        self.arrived()
    }

    fn arrived(&self) -> bool {
        self.mapped.lock().is_some()
    }

    /// Blocks until the copy has arrived (also when another thread's poll delivers it), then hands `row_texels` each
    /// row, top first, straight from the mapped buffer. Not for a browser, where it would wait
    /// forever.
    pub fn wait(self, gpu: &Gpu, row_texels: impl FnMut(u32, &[u8])) -> Result<(), ReadbackError> {
        let poll = |kind| gpu.device.poll(kind).map(drop).map_err(|e| ReadbackError::Map(e.to_string()));
        self.mapped.wait(|| poll(wgpu::PollType::wait_indefinitely()), || poll(wgpu::PollType::Poll))?;
        self.rows(row_texels)
    }

    /// Hands `row_texels` each row once [`Readback::is_ready`] said so; fails if the map failed
    /// or has not completed.
    pub fn rows(self, mut row_texels: impl FnMut(u32, &[u8])) -> Result<(), ReadbackError> {
        let result = self.mapped.lock().take();
        result
            .ok_or_else(|| ReadbackError::Map("the copy has not arrived yet".into()))?
            .map_err(|e| ReadbackError::Map(e.to_string()))?;
        let slice = self.buffer.slice(..);
        let data = slice.get_mapped_range().map_err(|e| ReadbackError::Map(e.to_string()))?;
        for r in 0..self.height {
            let start = (r * self.padded) as usize;
            row_texels(r, &data[start..start + self.row as usize]);
        }
        drop(data);
        self.buffer.unmap();
        Ok(())
    }

    /// The texels as f32 RGBA, for a copy of an `Rgba16Float` texture. Converted a row at a
    /// time (with the CPU's half-float instructions where it has them): per value, the
    /// conversion cost as much as the copy from the GPU.
    fn rgba16f(self, wait: Option<&Gpu>) -> Result<Vec<[f32; 4]>, ReadbackError> {
        use half::slice::{HalfBitsSliceExt as _, HalfFloatSliceExt as _};
        let width = self.width as usize;
        let mut pixels = vec![[0.0f32; 4]; width * self.height as usize];
        let mut bits = vec![0u16; width * 4];
        let convert = |r: u32, row: &[u8]| {
            // Little-endian half floats; copied out, since a mapped row need not be 2-aligned.
            for (b, pair) in bits.iter_mut().zip(row.chunks_exact(2)) {
                *b = u16::from_le_bytes([pair[0], pair[1]]);
            }
            let out = &mut pixels[r as usize * width..(r as usize + 1) * width];
            bits.reinterpret_cast::<half::f16>().convert_to_f32_slice(bytemuck::cast_slice_mut(out));
        };
        match wait {
            Some(gpu) => self.wait(gpu, convert)?,
            None => self.rows(convert)?,
        }
        Ok(pixels)
    }

    /// The texels as f32 RGBA, for a copy of a colour target of either kind.
    fn colour(self, colour: ColourTarget, wait: Option<&Gpu>) -> Result<Vec<[f32; 4]>, ReadbackError> {
        match colour {
            ColourTarget::Float => self.rgba16f(wait),
            ColourTarget::Display => {
                let bytes = self.bytes(wait)?;
                Ok(bytes.chunks_exact(4).map(|t| [0, 1, 2, 3].map(|c| f32::from(t[c]) / 255.0)).collect())
            }
        }
    }
}

/// Which colour target `texture` is, by its format (see [`ColourTarget::format`]).
fn colour_of(texture: &wgpu::Texture) -> ColourTarget {
    if texture.format() == ColourTarget::Display.format() { ColourTarget::Display } else { ColourTarget::Float }
}

/// A colour target's picture on its way back (see [`Readback`]): what
/// [`crate::Renderer::render_later`] returns.
pub struct PendingImage(Readback, ColourTarget);

impl PendingImage {
    pub fn new(gpu: &Gpu, texture: &wgpu::Texture) -> Self {
        let colour = colour_of(texture);
        let readback =
            Readback::start(gpu, texture, Subresource::default(), wgpu::TextureAspect::All, colour.bytes_per_texel());
        Self(readback, colour)
    }

    /// Whether the picture has arrived, without waiting.
    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        self.0.is_ready(gpu)
    }

    /// The picture, once [`PendingImage::is_ready`] said so.
    pub fn take(self) -> Result<FloatImage, ReadbackError> {
        let (width, height) = (self.0.width, self.0.height);
        Ok(FloatImage { width, height, pixels: self.0.colour(self.1, None)? })
    }
}

/// A `Depth32Float` texture's values on their way back (see [`Readback`]).
pub struct PendingDepth(Readback);

impl PendingDepth {
    pub fn new(gpu: &Gpu, texture: &wgpu::Texture) -> Self {
        Self(Readback::start(gpu, texture, Subresource::default(), wgpu::TextureAspect::DepthOnly, 4))
    }

    /// Whether the values have arrived, without waiting.
    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        self.0.is_ready(gpu)
    }

    /// The values row by row, once [`PendingDepth::is_ready`] said so.
    pub fn take(self) -> Result<Vec<f32>, ReadbackError> {
        Ok(bytemuck::pod_collect_to_vec(&self.0.bytes(None)?))
    }
}

/// [`Readback`] into one buffer, rows unpadded, waiting for it.
fn read_texture(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    at: Subresource,
    aspect: wgpu::TextureAspect,
    bytes_per_texel: u32,
) -> Result<Vec<u8>, ReadbackError> {
    Readback::start(gpu, texture, at, aspect, bytes_per_texel).bytes(Some(gpu))
}

/// RGBA as f32 from a colour target (either kind), waiting for it.
pub fn read_colour(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<[f32; 4]>, ReadbackError> {
    let colour = colour_of(texture);
    Readback::start(gpu, texture, Subresource::default(), wgpu::TextureAspect::All, colour.bytes_per_texel())
        .colour(colour, Some(gpu))
}

/// 8-bit RGBA from a colour target, waiting for it: for display, the bytes
/// [`crate::FloatImage::to_rgba8`] gives of [`read_colour`]'s picture (a display target's
/// are those already).
pub fn read_colour_as_rgba8(gpu: &Gpu, texture: &wgpu::Texture) -> Result<image::RgbaImage, ReadbackError> {
    let (width, height) = (texture.width(), texture.height());
    let at = Subresource::default();
    let bytes = match colour_of(texture) {
        ColourTarget::Display => read_texture(gpu, texture, at, wgpu::TextureAspect::All, 4)?,
        ColourTarget::Float => {
            let mut bytes = Vec::with_capacity(width as usize * height as usize * 4);
            Readback::start(gpu, texture, at, wgpu::TextureAspect::All, 8)
                .wait(gpu, |_, row| crate::encode::rgba16f_to_rgba8(row, &mut bytes))?;
            bytes
        }
    };
    Ok(image::RgbaImage::from_raw(width, height, bytes).expect("four bytes per pixel"))
}

/// Depth values from a `Depth32Float` texture.
pub fn read_depth32(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<f32>, ReadbackError> {
    let bytes = read_texture(gpu, texture, Subresource::default(), wgpu::TextureAspect::DepthOnly, 4)?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// The texels of an `R32Float` texture.
pub fn read_r32f(gpu: &Gpu, texture: &wgpu::Texture) -> Result<Vec<f32>, ReadbackError> {
    let bytes = read_texture(gpu, texture, Subresource::default(), wgpu::TextureAspect::All, 4)?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// RGBA8 texels of one level and layer of an `Rgba8Unorm` texture.
pub fn read_rgba8(gpu: &Gpu, texture: &wgpu::Texture, at: Subresource) -> Result<Vec<u8>, ReadbackError> {
    read_texture(gpu, texture, at, wgpu::TextureAspect::All, 4)
}

/// The bytes of a buffer (made with `COPY_SRC`), once the work queued before has run.
pub fn read_buffer(gpu: &Gpu, source: &wgpu::Buffer) -> Result<Vec<u8>, ReadbackError> {
    Readback::of_buffer(gpu, source)?.bytes(Some(gpu))
}

impl Readback {
    /// Queues the copy of a buffer (made with `COPY_SRC`) after the work already submitted,
    /// and asks for it to be mapped once it is done.
    pub fn of_buffer(gpu: &Gpu, source: &wgpu::Buffer) -> Result<Self, ReadbackError> {
        let size = source.size();
        // The whole buffer as one row.
        let row = u32::try_from(size).map_err(|_| ReadbackError::Map(format!("a {size}-byte buffer")))?;
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(source, 0, &buffer, 0, size);
        gpu.queue.submit([encoder.finish()]);
        Ok(Self::map(buffer, row, 1, row, row))
    }

    /// The copy's bytes, rows unpadded: waiting for them with `wait`, else once
    /// [`Readback::is_ready`] said so.
    pub fn bytes(self, wait: Option<&Gpu>) -> Result<Vec<u8>, ReadbackError> {
        let mut out = Vec::new();
        let append = |_: u32, row: &[u8]| out.extend_from_slice(row);
        match wait {
            Some(gpu) => self.wait(gpu, append)?,
            None => self.rows(append)?,
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};

    /// The race a shared device allows, forced: the device is idle, but the callback runs
    /// in another thread only after the waiter's idle poll has returned. The waiter must get
    /// the outcome all the same, however late it comes.
    #[test]
    fn an_outcome_delivered_after_the_idle_poll_is_waited_for() {
        let mapped = Arc::new(Mapped::default());
        let idle_returned = Arc::new(AtomicBool::new(false));
        let deliverer = {
            let (mapped, idle_returned) = (Arc::clone(&mapped), Arc::clone(&idle_returned));
            std::thread::spawn(move || {
                while !idle_returned.load(Ordering::SeqCst) {
                    std::thread::yield_now();
                }
                std::thread::sleep(Duration::from_millis(50));
                mapped.deliver(Ok(()));
            })
        };
        let polls = std::cell::Cell::new(0);
        let waited = mapped.wait(
            || {
                idle_returned.store(true, Ordering::SeqCst);
                Ok(())
            },
            || {
                polls.set(polls.get() + 1);
                Ok(())
            },
        );
        deliverer.join().unwrap();
        assert!(waited.is_ok());
        assert!(matches!(*mapped.lock(), Some(Ok(()))), "the outcome arrived before the wait ended");
        assert!(polls.get() >= 1, "the waiter polled again in case nobody else would");
    }

    /// A poll that fails ends the wait with its error instead of waiting forever.
    #[test]
    fn a_failing_poll_ends_the_wait() {
        let mapped = Mapped::default();
        let waited = mapped.wait(|| Ok(()), || Err(ReadbackError::Map("device lost".into())));
        assert!(matches!(waited, Err(ReadbackError::Map(m)) if m == "device lost"));
    }
}
