//! The workbench's egui UI, drawn by the native app (`crates/gui`) and the page (`crates/web`)
//! from one [`shadelab_workbench::Session`]: the task list with live verdicts, Check and its
//! report, the toolbar, the diagnostics, the lab's keys, the pictures in each compare
//! mode, and the editor of the app that edits the files itself (the page). Each piece reads the session and answers with [`Event`]s, which the app hands to the
//! session; nothing here changes it, so both apps behave alike by construction.

mod compare;
mod editor;
mod keys;
mod measurement;
mod panels;
mod parameters;
mod pictures;
mod screenshot;
mod textures;
mod views;
mod window;

pub use compare::{Arrangement, Placed, Textures, pictures};
pub use editor::{FilesEdited, files_editor, function_links};
pub use keys::lab_keys;
pub use measurement::Measured;
pub use panels::{Toolbar, check_section, diagnostics, lab_list, shader_status_line, task_list, toolbar, view_legend};
pub use parameters::parameters;
pub use pictures::{PaintPicture, egui_image, inspection};
pub use screenshot::{Screenshots, file_name as screenshot_name};
pub use shadelab_workbench::{Event, Heat};
pub use textures::{HeatMap, ReadBack};
pub use views::views;
pub use window::{Layout, PanelShapes, Shell, Window, noted_panel};
