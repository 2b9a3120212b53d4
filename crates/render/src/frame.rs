//! What a render produces: a float image (and optionally the light's depth map), with timings
//! and the passes drawn.

use crate::picture::{DepthImage, FloatImage};
use std::time::Duration;

#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// Encode, submit and wait for the GPU (not the readback).
    pub render: Duration,
    /// From the start of the first pass to the end of the last, by the GPU's timestamps, on
    /// adapters that have them.
    pub gpu: Option<Duration>,
    pub readback: Duration,
}

impl Timings {
    /// The GPU's time where the adapter measures it, the wall-clock render time otherwise.
    pub fn frame(&self) -> Duration {
        self.gpu.unwrap_or(self.render)
    }
}

#[derive(Clone, Debug)]
pub struct Frame {
    pub image: FloatImage,
    /// The light's depth map, when the request asked for it and the scene has one.
    pub shadow_map: Option<DepthImage>,
    /// The passes this frame ran: the plan's, less the shadow map's when the map was reused
    /// (same light, casters and shaders).
    pub passes: Vec<crate::plan::Pass>,
    /// The camera's depth buffer ([0, 1], row-major), when the request asked for it.
    pub depth: Option<Vec<f32>>,
    pub timings: Timings,
}
