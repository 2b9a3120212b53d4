//! shadelab's workbench: the lab rendered live with the student's shaders, reloaded on every
//! save, errors shown in place while the last good shader keeps rendering, and the
//! reference beside it.

pub mod app;
pub mod camera;
pub mod watcher;
pub mod worker;

pub use app::{CompareMode, Options, ShaderStatus, TaskStatus, WATCHDOG, Workbench};
