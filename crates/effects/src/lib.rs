//! The work a workbench [`Session`](shadelab_workbench::Session) asks for, carried out on one
//! device without waiting, and answered as the session's [`Event`]s: written once for both
//! drivers. In the page [`polled::Polled`] calls [`Executor::poll`] each frame from the
//! browser's event loop, which must never block; natively a [`worker::Worker`], a thread that
//! may wait, calls [`Executor::wait`].
//!
//! What differs between them stays with them: how pictures reach the screen (the page hands
//! egui the renderers' own textures, natively they are read back for egui's), when a compile
//! runs (after the text rests, or on a save), and the faults only one platform survives (the
//! watchdog and device-loss retry natively, the stall note in the page).

use shadelab_grade::manifest::LoadedTask;
use shadelab_grade::polled::{Checker, Run, Scope};
use shadelab_grade::reference::Reference;
use shadelab_render::assets::Assets;
use shadelab_render::shader::{Diagnostic, ShaderSet};
use shadelab_render::{ColourTarget, Gpu, Lab, Pairs, PendingComparison, RenderRequest, Scene, View};
use shadelab_workbench::{Event, Truth};
use std::collections::HashMap;
use std::hash::Hash;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::atomic::{AtomicBool, Ordering};

mod difference;
mod judge;
mod later;
// The measurement that times its frames and casts its rays at once, for a thread that may take
// its time: not in the page, whose one thread must not wait (it measures `later`).
#[cfg(not(target_arch = "wasm32"))]
mod measure;

pub use difference::{Difference, PendingDifference};
pub use later::PendingMeasure;
// The page's driver, for an event loop that must never wait.
pub mod polled;
#[cfg(not(target_arch = "wasm32"))]
pub use measure::ToMeasure;
// The native workbench's threads, which carry the effects out with the file system at hand.
#[cfg(not(target_arch = "wasm32"))]
pub mod worker;

/// The student's and the reference's renderers of every scene, each lab's checker, and the
/// readings and checks under way.
pub struct Executor<K, A> {
    gpu: Gpu,
    assets: A,
    /// The reference's code and known mistakes.
    pack: Reference,
    /// The reference's code of each lab, as read from `pack` once for the pairs and the
    /// checkers.
    references: Vec<ShaderSet>,
    tasks: Vec<LoadedTask>,
    pairs: Pairs<K, A>,
    /// Per lab, made when first asked: it keeps the reference's pictures between checks.
    checkers: HashMap<Lab, Checker<A>>,
    /// Both sides' readings of the pinned pixel, on their way.
    inspecting: Option<(PendingComparison, [u32; 2])>,
    /// Check of one task, with its id in the session.
    check: Option<(u64, Lab, Run)>,
    /// The live verdicts' check of a lab.
    live: Option<(Lab, Run)>,
    /// A measurement on its way back, with its frame in the session.
    measuring: Option<(u64, PendingMeasure)>,
    /// Answers known as soon as their effect was asked for (one that could not start).
    answers: Vec<Event>,
}

impl<K: Eq + Hash, A: Assets + Clone> Executor<K, A> {
    /// The executor of `labs` on `gpu`: scenes name meshes and textures in `assets`, `tasks`
    /// are judged against `pack`'s reference, and pictures are drawn into `colour` targets
    /// (see [`Pairs::new`]).
    pub fn new(
        gpu: &Gpu,
        assets: A,
        tasks: Vec<LoadedTask>,
        pack: Reference,
        labs: &[Lab],
        colour: ColourTarget,
    ) -> Result<Self, String> {
        let references: Vec<ShaderSet> = labs.iter().map(|&lab| reference(&pack, lab)).collect::<Result<_, _>>()?;
        Ok(Self {
            gpu: gpu.clone(),
            pairs: Pairs::new(gpu, assets.clone(), references.clone(), colour),
            references,
            assets,
            pack,
            tasks,
            checkers: HashMap::new(),
            inspecting: None,
            check: None,
            live: None,
            measuring: None,
            answers: Vec::new(),
        })
    }

    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The picture pairs, which each driver draws in its own way.
    pub fn pairs(&mut self) -> &mut Pairs<K, A> {
        &mut self.pairs
    }

    /// Compiles the student's `code` into the pair of `first`, made for `scene` when missing;
    /// the lab's other pairs draw it once they are asked for (see [`Pairs::compile`]). Checks
    /// under way were of the code before, and would mislead: they are dropped, as the session
    /// drops their wait.
    pub fn compile(
        &mut self,
        code: ShaderSet,
        first: K,
        scene: impl FnOnce() -> Result<Scene, String>,
    ) -> Result<Result<(), Vec<Diagnostic>>, String> {
        self.check = None;
        self.live = None;
        self.pairs.compile(code, first, scene)
    }

    /// Starts reading both sides' values at `pixel` of `request` in the pair of `key` (answered
    /// by [`Event::Inspected`]); a reading under way is of a pixel no longer asked for.
    pub fn inspect(
        &mut self,
        key: K,
        scene: impl FnOnce() -> Result<Scene, String>,
        request: &RenderRequest,
        pixel: [u32; 2],
    ) {
        match self.pairs.inspect(key, scene, request, pixel) {
            Ok(pending) => self.inspecting = Some((pending, pixel)),
            Err(e) => self.answers.push(Event::Inspected { pixel, comparison: Err(e) }),
        }
    }

    /// Starts measuring `request`'s pair of `key` against its lab's truth without waiting
    /// (answered by [`Event::Measured`] under `frame`): the pictures read back as the GPU
    /// finishes them, the rays to the light cast a share at each [`Executor::poll`]. A
    /// measurement under way is of a picture no longer asked for.
    pub fn measure_later(
        &mut self,
        frame: u64,
        key: K,
        scene: impl FnOnce() -> Result<Scene, String>,
        request: &RenderRequest,
    ) {
        self.measuring = None;
        let started = self.pairs.get(key, scene).and_then(|[student, reference]| {
            let lab = reference.scene().lab;
            let truth = Truth::of(lab).ok_or_else(|| format!("the {lab} lab has nothing to measure against"))?;
            let term = judge::measured(request, truth);
            let pending = match truth {
                Truth::Visibility => {
                    let (theirs, depth) = reference.render_later_with_depth(&term).map_err(|e| e.to_string())?;
                    let term = RenderRequest { read_depth: false, ..term.clone() };
                    let yours = student.render_later(&term).map_err(judge::yours_failed)?;
                    let scene = reference.scene().clone();
                    PendingMeasure::visibility([yours, theirs], depth, scene, term)
                }
                Truth::Supersampled => {
                    let yours = student.render_later(&term).map_err(judge::yours_failed)?;
                    let theirs = reference.render_later(&term).map_err(|e| e.to_string())?;
                    let big = reference.render_later(&shadelab_sweep::supersampled::truth_request(&term));
                    let big = big.map_err(|e| e.to_string())?;
                    PendingMeasure::supersampled([yours, theirs, big])
                }
            };
            // A frame of the final image each, the shadow map drawn anew, as the native
            // measurement times them.
            let timed = RenderRequest { view: View::Final, read_depth: false, time: term.time + 1e-4, ..term };
            let yours = student.time_later(&timed).map_err(judge::yours_failed)?;
            let theirs = reference.time_later(&timed).map_err(|e| e.to_string())?;
            Ok(pending.timed(yours.zip(theirs).map(|(yours, theirs)| [yours, theirs])))
        });
        match started {
            Ok(pending) => self.measuring = Some((frame, pending)),
            Err(e) => self.answers.push(Event::Measured { frame, result: Err(e) }),
        }
    }

    /// Starts Check of `task` with the student's files of its lab, which `student` reads
    /// (answered by [`Event::Checked`] under `id`).
    pub fn check(&mut self, id: u64, task: &str, student: impl FnOnce(Lab) -> Result<ShaderSet, String>) {
        let started = self.lab_of(task).and_then(|lab| {
            let student = student(lab)?;
            Ok((lab, self.checker(lab)?.start(&student, Scope::Task(task))))
        });
        match started {
            Ok((lab, run)) => self.check = Some((id, lab, run)),
            Err(e) => self.answers.push(Event::Checked { id, result: Err(e) }),
        }
    }

    /// Starts the live verdicts of `student`'s lab (answered by [`Event::LabChecked`]); a
    /// check of them under way is of older code.
    pub fn check_lab(&mut self, student: &ShaderSet) -> Result<(), String> {
        let lab = Lab::from_name(&student.lab).map_err(|e| e.to_string())?;
        let run = self.checker(lab)?.start(student, Scope::Lab);
        self.live = Some((lab, run));
        Ok(())
    }

    /// The answers that have arrived, without waiting.
    pub fn poll(&mut self) -> Vec<Event> {
        let mut events = std::mem::take(&mut self.answers);
        if self.inspecting.as_ref().is_some_and(|(pending, _)| pending.is_ready(&self.gpu))
            && let Some((pending, pixel)) = self.inspecting.take()
        {
            events.push(Event::Inspected { pixel, comparison: pending.take() });
        }
        if let Some((frame, pending)) = self.measuring.take() {
            match pending.step(&self.gpu, &self.assets) {
                later::Step::Waiting(pending) => self.measuring = Some((frame, *pending)),
                later::Step::Done(result) => events.push(Event::Measured { frame, result: result.map(Box::new) }),
            }
        }
        if let Some((lab, run)) = &mut self.live
            && let Some(reports) = self.checkers.get_mut(lab).and_then(|checker| checker.poll(run))
        {
            events.push(Event::LabChecked(reports));
            self.live = None;
        }
        if let Some((id, lab, run)) = &mut self.check
            && let Some(reports) = self.checkers.get_mut(lab).and_then(|checker| checker.poll(run))
        {
            let result = reports.into_iter().next().map(Box::new);
            events.push(Event::Checked { id: *id, result: result.ok_or_else(|| "the task was not judged".to_owned()) });
            self.check = None;
        }
        events
    }

    /// The answers of everything under way, polling the device until they are in: for a
    /// thread that may wait (a browser's event loop delivers the readbacks instead, so this
    /// would wait forever there).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait(&mut self) -> Vec<Event> {
        self.wait_unless(&AtomicBool::new(false))
    }

    /// [`Executor::wait`] until `stop` is set: what is under way then is answered as stopped
    /// (a worker told to stop stops after the render it is in, not after a whole check).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait_unless(&mut self, stop: &AtomicBool) -> Vec<Event> {
        let mut events = self.poll();
        while self.under_way() {
            if stop.load(Ordering::Relaxed) {
                self.drop_all("stopped", &mut events);
                break;
            }
            if let Err(e) = self.gpu.device.poll(shadelab_render::wgpu::PollType::wait_indefinitely()) {
                self.drop_all(&format!("the device: {e}"), &mut events);
                break;
            }
            events.extend(self.poll());
        }
        events
    }

    /// Whether a reading, a check or a measurement is under way.
    pub fn under_way(&self) -> bool {
        self.inspecting.is_some() || self.check.is_some() || self.live.is_some() || self.measuring.is_some()
    }

    /// How many of the live verdicts' tasks have been judged, of how many, while they run.
    pub fn live_progress(&self) -> Option<(usize, usize)> {
        let (lab, run) = self.live.as_ref()?;
        Some(self.checkers.get(lab)?.progress(run))
    }

    /// Whether Check, its task having failed, is looking for the known mistake that explains
    /// the pictures.
    pub fn diagnosing(&self) -> bool {
        self.check.as_ref().is_some_and(|(.., run)| run.diagnosing())
    }

    /// Answers everything under way with `why`: the device that would deliver it failed.
    #[cfg(not(target_arch = "wasm32"))]
    fn drop_all(&mut self, why: &str, events: &mut Vec<Event>) {
        if let Some((_, pixel)) = self.inspecting.take() {
            events.push(Event::Inspected { pixel, comparison: Err(why.to_owned()) });
        }
        if let Some((id, ..)) = self.check.take() {
            events.push(Event::Checked { id, result: Err(why.to_owned()) });
        }
        if let Some((frame, _)) = self.measuring.take() {
            events.push(Event::Measured { frame, result: Err(why.to_owned()) });
        }
        self.live = None;
    }

    fn lab_of(&self, id: &str) -> Result<Lab, String> {
        let task = self.tasks.iter().find(|t| t.task.id == id);
        task.map(LoadedTask::lab).ok_or_else(|| format!("no task `{id}`"))
    }

    /// The lab's checker, made the first time.
    fn checker(&mut self, lab: Lab) -> Result<&mut Checker<A>, String> {
        use std::collections::hash_map::Entry;
        Ok(match self.checkers.entry(lab) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(slot) => {
                let read = self.references.iter().find(|set| set.lab == lab.name()).cloned();
                let code = read.map_or_else(|| reference(&self.pack, lab), Ok)?;
                slot.insert(Checker::new(&self.gpu, self.assets.clone(), &self.tasks, code, &self.pack))
            }
        })
    }
}

/// The reference's code of `lab`.
fn reference(pack: &Reference, lab: Lab) -> Result<ShaderSet, String> {
    pack.lab(lab).map_err(|d| format!("the reference of the {lab} lab: {}", Diagnostic::one_line(&d)))
}
