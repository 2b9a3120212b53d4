//! shadelab's workbench: the lab rendered live with the student's shaders, reloaded on every
//! save, errors shown in place while the last good shader keeps rendering, and the
//! reference beside it.

pub mod camera;
mod panels;
pub mod watcher;
mod workbench;
pub mod worker;

pub use shadelab_render::CompareMode;
pub use workbench::{Options, ShaderStatus, TaskStatus, WATCHDOG, Workbench};
