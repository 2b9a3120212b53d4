//! shadelab's renderer: the lab scenes drawn headlessly with a student's (or the reference)
//! WGSL, with every shader error returned as a located [`shader::Diagnostic`].
//!
//! The flow, one module per step:
//! [`scene`] (JSON) and `request` ([`RenderRequest`], [`View`]) → [`plan`] (the passes it
//! needs) → [`shader`] (load, compose, validate) → `renderer` ([`Renderer`] executes the plan
//! with the passes in `passes/`) → `frame` ([`Frame`]: float image and timings). `labs/`
//! describes each lab once ([`Lab`]); every step asks it. The modules whose types are
//! re-exported here are private; the rest are the API of their step.

pub mod assets;
mod compare;
mod encode;
mod frame;
mod gpu;
pub mod inspect;
pub mod json;
mod labs;
pub mod math;
pub mod mesh;
mod parameter;
mod passes;
mod picture;
mod pictures;
pub mod plan;
mod renderer;
mod renderers;
mod request;
pub mod scene;
pub mod shader;
mod switches;
pub mod target;
pub mod texture;
mod timer;
mod view;

pub use compare::{CompareMode, Shown};
pub use frame::{Frame, Timings};
pub use gpu::{AdapterSummary, Gpu, GpuError};
pub use labs::{
    CheckedLab, Control, Draw, Lab, LabSpec, LabView, PcfKernel, SHADOW_TERM_DONT_CARE, TextureKind, UnknownLab,
};
pub use parameter::{Parameter, Range, SHADOW_FILTERS};
pub use passes::ColourTarget;
pub use picture::{DepthImage, FloatImage};
pub use pictures::Pictures;
pub use renderer::{PendingReading, RenderError, Renderer};
pub use renderers::{Pair, Pairs, PendingComparison, Renderers};
pub use request::{Crop, RenderRequest};
pub use scene::{Msaa, Scene, Tuning};
pub use switches::Switches;
pub use timer::PendingTime;
pub use view::View;
/// A hash of the renderer's sources (Rust and WGSL) and of the dependency versions it was built
/// with: two builds that may draw differently have different fingerprints.
pub const FINGERPRINT: &str = env!("SHADELAB_RENDER_FINGERPRINT");
/// The wgpu this crate renders with, for callers that pick backends or adapters.
pub use wgpu;

use std::path::{Path, PathBuf};

/// Mesa's Wayland loader prints "error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment" at every device creation where the variable is unset (a headless machine, a
/// container, Gradescope): noise above the diagnostics a user reads. Any absolute path
/// silences it; this sets the temporary folder. A set variable is left as it is.
///
/// # Safety
/// It sets an environment variable: call it before any other thread exists (first thing in
/// `main`).
pub unsafe fn quiet_mesa() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: the caller promises no other thread exists to read the environment.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
}

/// The checkout's root: where `tasks/`, `shaders/`, `solutions/` and `assets/` live. The
/// current directory when it holds `tasks/` and `assets/` (a checkout, or an unpacked
/// release), otherwise the checkout this crate was built from.
pub fn workspace_root() -> PathBuf {
    if let Ok(cwd) = std::env::current_dir()
        && cwd.join("tasks").is_dir()
        && cwd.join("assets").is_dir()
    {
        return cwd;
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    built.canonicalize().unwrap_or(built)
}
