//! The workbench's egui UI, drawn by the native app (`crates/gui`) and the page (`crates/web`)
//! from one [`shadelab_workbench::Session`]: the task list with live verdicts, Check and its
//! report, the toolbar, the diagnostics, the lab's keys, and the pictures in each compare
//! mode. Each piece reads the session and answers with [`Event`]s, which the app hands to the
//! session; nothing here changes it, so both apps behave alike by construction.

mod compare;
mod keys;
mod panels;
mod pictures;

pub use compare::{Arrangement, Heat, Placed, Textures, pictures};
pub use keys::lab_keys;
pub use panels::{Toolbar, check_section, diagnostics, shader_status_line, task_list, toolbar, view_legend};
pub use pictures::inspection;
pub use shadelab_workbench::Event;
