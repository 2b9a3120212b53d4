//! The work a session asks for. A driver carries each out in its own way (a worker thread
//! natively, the event loop in the page) and reports what came of it as an [`crate::Event`].

use shadelab_render::{Lab, RenderRequest, Shown};

/// One picture pair to draw: the student's and the reference's of the same request.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Counts up with each frame asked for; the driver reports the pictures under it.
    pub id: u64,
    /// The scene's manifest path, relative to `tasks/` (renderers are kept per scene).
    pub scene: String,
    pub request: RenderRequest,
    /// The pictures the compare mode puts on screen: a driver that can draw them first does,
    /// and the rest of the pair once no newer frame comes (the camera rests).
    pub shown: Shown,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Compile the student's files of `lab` (answered by [`crate::Event::Compiled`]), for
    /// the open task's scene (its manifest path, relative to `tasks/`) first: it is drawn next.
    Compile { lab: Lab, scene: String },
    /// Draw a picture pair (answered by [`crate::Event::Drawn`] or
    /// [`crate::Event::DrawFailed`]).
    Render(Frame),
    /// Read both sides' values at `pixel` of `frame`'s pictures (answered by
    /// [`crate::Event::Inspected`]).
    Inspect { pixel: [u32; 2], frame: Frame },
    /// Grade `task` on its public views with hints (answered by [`crate::Event::Checked`]
    /// with the same `id`).
    Check { id: u64, task: String },
    /// Grade every task of `lab` on its public views, for the task list's live verdicts
    /// (answered by [`crate::Event::LabChecked`]).
    CheckLab { lab: Lab },
    /// Measure both sides of `frame`'s pictures against exact visibility, and time them
    /// (answered by [`crate::Event::Measured`] under the frame's id).
    Measure(Frame),
    /// Keep the saved views, as [`crate::views_to_json`] writes them, for the next run (a
    /// failure is answered by [`crate::Event::ViewsNotKept`]).
    KeepViews(String),
}
