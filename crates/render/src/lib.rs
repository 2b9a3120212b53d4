//! shadelab's renderer: the lab scenes drawn headlessly with a student's (or the reference)
//! WGSL, with every shader error returned as a located [`shader::Diagnostic`].
//!
//! The flow, one module per step:
//! [`scene`] (JSON) and [`request`] (what to show) → [`plan`] (passes it needs) → [`shader`]
//! (load, compose, validate) → [`renderer`] (executes the plan with [`passes`]) → [`frame`]
//! (float image + timings). [`labs`] describes each lab once; every step asks it.

pub mod frame;
pub mod gpu;
pub mod json;
pub mod labs;
pub mod math;
pub mod mesh;
pub mod passes;
pub mod plan;
pub mod renderer;
pub mod request;
pub mod scene;
pub mod shader;
pub mod target;
pub mod texture;
pub mod timer;

pub use frame::{DepthImage, FloatImage, Frame};
pub use gpu::Gpu;
pub use labs::{CheckedLab, Control, Lab, SHADOW_TERM_DONT_CARE, UnknownLab};
pub use renderer::{RenderError, Renderer};
pub use request::{RenderRequest, View};
pub use scene::{Msaa, Scene};
/// A hash of the renderer's sources (Rust and WGSL) and of the dependency versions it was built
/// with: two builds that may draw differently have different fingerprints.
pub const FINGERPRINT: &str = env!("SHADELAB_RENDER_FINGERPRINT");
/// The wgpu this crate renders with, for callers that pick backends or adapters.
pub use wgpu;

use std::path::{Path, PathBuf};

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
