//! shadelab's native workbench: the lab rendered live with the student's shaders, reloaded on
//! every save, errors shown in place while the last good shader keeps rendering, and the
//! reference beside it. The state and the UI are shared with the page
//! (`shadelab-workbench`, `shadelab-widgets`); this crate is their native driver: it starts the
//! worker threads (`shadelab_effects::worker`), and keeps the watchdog and the file watcher.

mod panels;
pub mod watcher;
mod workbench;

pub use shadelab_render::CompareMode;
pub use shadelab_workbench::{Check, Event, Session, ShaderStatus, TaskStatus};
pub use workbench::{Options, WATCHDOG, Workbench};
