//! The page's frame benchmark (`?bench`, with `&lab=envmap` for another lab): the reference
//! drawn at the sizes and sample counts the original WebGL lab was timed at (the shadow lab
//! with 3x3 PCF, as it was), up to the
//! browser's word that the GPU has finished (`onSubmittedWorkDone`), as the original's frames
//! were timed up to `gl.finish`.
//!
//! That word comes late and after a delay of its own (in headless Chromium about 0.7 s, the
//! page's own frame and the compositor included), so one frame's wait says little. Batches of
//! [`SHORT`] and of [`LONG`] frames are drawn back to back instead, and a frame's time is the
//! difference of their medians over the difference of their lengths: the fixed delay cancels.
//! The results are published in the page's status; `cargo bench -p shadelab-web` prints them.

use eframe::egui_wgpu::wgpu;
use serde::Serialize;
use shadelab_render::scene::Msaa;
use shadelab_render::{Control, RenderRequest, Renderer, Scene};
use std::sync::{Arc, Mutex};
use web_time::Instant;

/// Batches drawn before the timed ones (the first pays for pipeline compiles).
const WARM_UP: usize = 2;
/// Timed batches of each length.
const BATCHES: usize = 5;
pub const SHORT: usize = 2;
pub const LONG: usize = 12;
const CASES: [(u32, Msaa); 4] = [(512, Msaa::X4), (512, Msaa::Off), (1024, Msaa::X4), (1024, Msaa::Off)];

#[derive(Clone, Debug, Serialize)]
pub struct Timing {
    pub size: u32,
    pub msaa: bool,
    /// One frame's time: the slope between the batch lengths.
    pub frame_ms: f64,
    /// The median wait for a batch of [`SHORT`] frames, fixed delay and all.
    pub short_batch_ms: f64,
    pub long_batch_ms: f64,
}

#[derive(Default)]
pub struct Bench {
    case: usize,
    /// Each finished batch: its length and how long it took.
    batches: Vec<(usize, f64)>,
    in_flight: Option<Arc<Mutex<Option<f64>>>>,
    pub results: Vec<Timing>,
    pub error: Option<String>,
}

impl Bench {
    /// The length of the batch to draw next: short and long in turn.
    fn next_length(&self) -> usize {
        if self.batches.len().is_multiple_of(2) { SHORT } else { LONG }
    }

    pub fn done(&self) -> bool {
        self.case >= CASES.len() || self.error.is_some()
    }

    /// Takes the frame in flight if the GPU has finished it, and starts the next one.
    pub fn step(&mut self, renderer: &mut Renderer, scene: &Scene, time: f64, queue: &wgpu::Queue) {
        if let Some(slot) = &self.in_flight {
            let Some(ms) = *slot.lock().expect("not poisoned") else { return };
            self.in_flight = None;
            let length = self.next_length();
            self.batches.push((length, ms));
            if self.batches.len() == 2 * (WARM_UP + BATCHES) {
                let timed = self.batches.split_off(2 * WARM_UP);
                let median = |n: usize| {
                    let mut t: Vec<f64> = timed.iter().filter(|b| b.0 == n).map(|b| b.1).collect();
                    t.sort_by(f64::total_cmp);
                    t[t.len() / 2]
                };
                let (short, long) = (median(SHORT), median(LONG));
                let (size, msaa) = CASES[self.case];
                self.results.push(Timing {
                    size,
                    msaa: msaa == Msaa::X4,
                    frame_ms: (long - short) / (LONG - SHORT) as f64,
                    short_batch_ms: short,
                    long_batch_ms: long,
                });
                self.batches.clear();
                self.case += 1;
            }
        }
        if self.done() {
            return;
        }
        let (size, msaa) = CASES[self.case];
        let mut request = RenderRequest::new(scene, size, size, time);
        request.msaa = msaa;
        // The original's shadow lab was timed with its 3x3 PCF on.
        request.pcf = renderer.lab().has_control(Control::Pcf).then_some(true);
        let started = Instant::now();
        for frame in 0..self.next_length() {
            // Each frame of a batch is its own picture, as an animation's are.
            request.time = time + frame as f64 * 0.01;
            if let Err(e) = renderer.draw(&request) {
                self.error = Some(e.to_string());
                return;
            }
        }
        let slot = Arc::new(Mutex::new(None));
        let sink = Arc::clone(&slot);
        queue.on_submitted_work_done(move || {
            *sink.lock().expect("not poisoned") = Some(started.elapsed().as_secs_f64() * 1e3);
        });
        self.in_flight = Some(slot);
    }
}
