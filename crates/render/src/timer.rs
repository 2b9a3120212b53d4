//! GPU time of a frame from timestamp queries, where the adapter has them: a timestamp at the
//! start of the frame's first pass and one at the end of its last.

use crate::gpu::Gpu;
use crate::target::{Readback, ReadbackError};
use std::time::Duration;

pub struct GpuTimer {
    queries: wgpu::QuerySet,
    resolved: wgpu::Buffer,
    readback: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period: f32,
}

/// Where a pass writes its timestamps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stamp {
    Start,
    End,
    Both,
}

impl GpuTimer {
    /// A timer, when the device was created with timestamp queries.
    pub fn new(gpu: &Gpu) -> Option<Self> {
        if !gpu.device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let device = &gpu.device;
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("frame timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolved: buffer("timestamps", wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            readback: buffer("timestamps readback", wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST),
            period: gpu.queue.get_timestamp_period(),
        })
    }

    pub fn writes(&self, stamp: Stamp) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: (stamp != Stamp::End).then_some(0),
            end_of_pass_write_index: (stamp != Stamp::Start).then_some(1),
        }
    }

    /// Copies the frame's timestamps where [`GpuTimer::read`] finds them.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.queries, 0..2, &self.resolved, 0);
        encoder.copy_buffer_to_buffer(&self.resolved, 0, &self.readback, 0, 16);
    }

    /// Starts reading the last frame's timestamps back without waiting: for a caller that must
    /// not block (the page). The copy is queued after that frame, before any later one.
    pub fn read_later(&self, gpu: &Gpu) -> Result<PendingTime, ReadbackError> {
        Ok(PendingTime { readback: Readback::of_buffer(gpu, &self.resolved)?, period: self.period })
    }

    /// The time between the two timestamps, once the frame's commands are done.
    pub fn read(&self, gpu: &Gpu) -> Option<Duration> {
        let slice = self.readback.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = sender.send(r);
        });
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        receiver.recv().ok()?.ok()?;
        let ticks: Option<[u64; 2]> =
            slice.get_mapped_range().ok().map(|view| bytemuck::pod_read_unaligned(&view[..16]));
        // Unmapped whatever happened, or the next frame could not copy into it.
        self.readback.unmap();
        between(ticks?, self.period)
    }
}

/// The time from the first of two timestamps to the second, `period` nanoseconds a tick;
/// `None` when they run backwards.
fn between(ticks: [u64; 2], period: f32) -> Option<Duration> {
    let nanos = ticks[1].checked_sub(ticks[0])? as f64 * f64::from(period);
    Some(Duration::from_nanos(nanos as u64))
}

/// A frame's GPU time on its way back (see [`Renderer::time_later`](crate::Renderer::time_later)).
pub struct PendingTime {
    readback: Readback,
    /// Nanoseconds per timestamp tick.
    period: f32,
}

impl PendingTime {
    /// Whether the timestamps have arrived, without waiting.
    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        self.readback.is_ready(gpu)
    }

    /// The time between the frame's first and last timestamp, once [`PendingTime::is_ready`];
    /// `None` when the copy failed or the stamps run backwards.
    pub fn take(self) -> Option<Duration> {
        let bytes = self.readback.bytes(None).ok()?;
        between(bytemuck::pod_read_unaligned(bytes.get(..16)?), self.period)
    }
}
