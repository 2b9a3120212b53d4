//! The page's frame benchmark (the page opened with `?bench`, with `&lab=envmap` for another
//! lab): the reference
//! drawn at the sizes and sample counts the original WebGL lab was timed at (the shadow lab
//! with 3x3 PCF, as it was), up to the
//! browser's word that the GPU has finished (`onSubmittedWorkDone`), as the original's frames
//! were timed up to `gl.finish`.
//!
//! That word comes late and after a delay of its own (in headless Chromium about 0.7 s, the
//! page's own frame and the compositor included), so one frame's wait says little. Batches of
//! [`SHORT`] and of [`LONG`] frames are drawn back to back instead, and a frame's time is the
//! difference of their medians over the difference of their lengths: the fixed delay cancels.
//! After a case's batches, [`STAMPED`] frames are timed by the GPU's own timestamps where the
//! browser has them, with the light moving (each frame draws the shadow map anew, as the
//! batches do) and then held still (the map kept: the main pass alone), which says where a
//! frame's time goes. The page publishes the results in its status; `cargo bench -p
//! shadelab-web --bench page_frame` prints them.
//!
//! It is the page's measuring tool, not its driver: the page only calls [`Bench::step`]
//! when its own work is done.

use serde::Serialize;
use shadelab_render::scene::Msaa;
use shadelab_render::{Control, Gpu, PendingTime, RenderRequest, Renderer, Scene};
use std::sync::{Arc, Mutex};
use web_time::{Duration, Instant};

/// Batches drawn before the timed ones (the first pays for pipeline compiles).
const WARM_UP: usize = 2;
/// Timed batches of each length.
const BATCHES: usize = 5;
pub const SHORT: usize = 2;
pub const LONG: usize = 12;
const CASES: [(u32, Msaa); 4] = [(512, Msaa::X4), (512, Msaa::Off), (1024, Msaa::X4), (1024, Msaa::Off)];
/// Frames of each case timed by timestamps, the light moving and then held.
pub const STAMPED: usize = 12;
/// How often the page looks for timestamps that came back.
const POLL: Duration = Duration::from_millis(20);

#[derive(Clone, Debug, Serialize)]
pub struct Timing {
    pub size: u32,
    pub msaa: bool,
    /// One frame's time: the slope between the batch lengths.
    pub frame_ms: f64,
    /// The median wait for a batch of [`SHORT`] frames, fixed delay and all.
    pub short_batch_ms: f64,
    pub long_batch_ms: f64,
    /// The median of the GPU's own time of a frame (its first pass's start to its last's
    /// end, by timestamps), the light moving; `None` where the browser has no timestamps.
    pub gpu_ms: Option<f64>,
    /// The same with the light held still, so the shadow map is kept: the main pass alone.
    pub gpu_still_ms: Option<f64>,
}

/// A case's figures while its timestamps come back.
struct Stamping {
    timing: Timing,
    /// Each frame's time on its way back, and whether the light was held for it.
    pending: Vec<(bool, PendingTime)>,
}

#[derive(Default)]
pub struct Bench {
    case: usize,
    /// Each finished batch: its length and how long it took.
    batches: Vec<(usize, f64)>,
    in_flight: Option<Arc<Mutex<Option<f64>>>>,
    stamping: Option<Stamping>,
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

    /// Takes the frame in flight if the GPU has finished it, and starts the next one: how
    /// soon to step again, where it is not `wake` (called once the GPU has finished a batch)
    /// that says so.
    pub fn step(
        &mut self,
        renderer: &mut Renderer,
        scene: &Scene,
        time: f64,
        gpu: &Gpu,
        wake: impl Fn() + Send + 'static,
    ) -> Option<Duration> {
        if let Some(stamping) = &mut self.stamping {
            if !stamping.pending.iter().all(|(_, p)| p.is_ready(gpu)) {
                return Some(POLL);
            }
            let Stamping { mut timing, pending } = self.stamping.take().expect("checked above");
            let mut times: [Vec<f64>; 2] = Default::default();
            for (still, time) in pending {
                times[usize::from(still)].extend(time.take().map(|t| t.as_secs_f64() * 1e3));
            }
            [timing.gpu_ms, timing.gpu_still_ms] = times.map(median);
            self.results.push(timing);
            self.case += 1;
            return Some(Duration::ZERO);
        }
        if let Some(slot) = &self.in_flight {
            let ms = (*slot.lock().expect("not poisoned"))?;
            self.in_flight = None;
            let length = self.next_length();
            self.batches.push((length, ms));
            if self.batches.len() == 2 * (WARM_UP + BATCHES) {
                let timed = self.batches.split_off(2 * WARM_UP);
                // Both lengths alternate, so each has its timed batches.
                let of_length = |n: usize| {
                    median(timed.iter().filter(|b| b.0 == n).map(|b| b.1).collect()).expect("batches of each length")
                };
                let (short, long) = (of_length(SHORT), of_length(LONG));
                let (size, msaa) = CASES[self.case];
                let timing = Timing {
                    size,
                    msaa: msaa == Msaa::X4,
                    frame_ms: (long - short) / (LONG - SHORT) as f64,
                    short_batch_ms: short,
                    long_batch_ms: long,
                    gpu_ms: None,
                    gpu_still_ms: None,
                };
                self.batches.clear();
                self.stamp(renderer, scene, time, timing);
                return Some(POLL);
            }
        }
        if self.done() {
            return None;
        }
        let mut request = case_request(renderer, scene, time, self.case);
        let started = Instant::now();
        for frame in 0..self.next_length() {
            // Each frame of a batch is its own picture, as an animation's are.
            request.time = time + frame as f64 * 0.01;
            if let Err(e) = renderer.draw(&request) {
                self.error = Some(e.to_string());
                return None;
            }
        }
        let slot = Arc::new(Mutex::new(None));
        let sink = Arc::clone(&slot);
        gpu.queue.on_submitted_work_done(move || {
            *sink.lock().expect("not poisoned") = Some(started.elapsed().as_secs_f64() * 1e3);
            wake();
        });
        self.in_flight = Some(slot);
        None
    }

    /// Draws a case's frames timed by timestamps, the light moving and then held, or records
    /// the case without them where the browser has none.
    fn stamp(&mut self, renderer: &mut Renderer, scene: &Scene, time: f64, timing: Timing) {
        let mut request = case_request(renderer, scene, time, self.case);
        let mut pending = Vec::new();
        // The held frames' first draws the map for the held light: it is not one of them.
        for frame in 0..2 * STAMPED + 1 {
            let still = frame > STAMPED;
            if frame <= STAMPED {
                request.time = time + frame as f64 * 0.01;
            }
            match renderer.time_later(&request) {
                Ok(Some(time)) if frame != STAMPED => pending.push((still, time)),
                Ok(_) => {}
                Err(e) => {
                    self.error = Some(e.to_string());
                    return;
                }
            }
        }
        self.stamping = Some(Stamping { timing, pending });
    }
}

/// The upper median of `times`; `None` when there are none.
fn median(mut times: Vec<f64>) -> Option<f64> {
    times.sort_by(f64::total_cmp);
    times.get(times.len() / 2).copied()
}

/// The request of case `case` at `time`.
fn case_request(renderer: &Renderer, scene: &Scene, time: f64, case: usize) -> RenderRequest {
    let (size, msaa) = CASES[case];
    let mut request = RenderRequest::new(scene, size, size, time);
    request.msaa = msaa;
    // The original's shadow lab was timed with its 3x3 PCF on.
    request.pcf = renderer.lab().has_control(Control::Pcf).then_some(true);
    request
}
