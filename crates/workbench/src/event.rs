//! What changes a session: what the student did (in the UI or with the lab's keys), and what
//! the platform's work brought back.

use shadelab_grade::report::TaskReport;
use shadelab_render::inspect::Comparison;
use shadelab_render::shader::Diagnostic;
use shadelab_render::{CompareMode, Control, Lab, Parameter, View};
use std::time::Duration;

#[derive(Clone, Debug)]
pub enum Event {
    // What the student does.
    /// Opens a task (by id); its lab's files are compiled when the lab changes.
    Select(String),
    /// Opens a lab's first task.
    SelectLab(Lab),
    Compare(CompareMode),
    /// Moves the wipe's line (0 left, 1 right).
    Wipe(f32),
    /// Moves the animation to this time (s); wrapped into the animation's range.
    Time(f64),
    /// Plays or pauses the animation (Space).
    TogglePlay,
    /// Time passed on the platform's clock (s): the animation moves while it plays.
    Tick(f64),
    /// Flips a lab switch (its checkbox or its key).
    Toggle(Control),
    /// Shows the final image or one of the lab's views.
    ShowView(View),
    Msaa(bool),
    /// The pictures' size in pixels (the viewport's, natively).
    Resize([u32; 2]),
    /// Turns the camera by a drag of this many pixels.
    Turn {
        dx: f64,
        dy: f64,
    },
    /// Flies for `seconds` along the held keys' axes, each -1, 0 or 1: W/S forward, D/A right,
    /// E/Q up.
    Fly {
        forward: f64,
        right: f64,
        up: f64,
        seconds: f64,
    },
    /// Puts the camera back where the scene's stands (R).
    ResetCamera,
    /// Sets one of the lab's parameters (the value of its range nearest this): both pictures
    /// are drawn with it.
    Tune(Parameter, f64),
    /// Returns every parameter to the scene's own value.
    ResetParameters,
    /// Measures the pictures the camera rests on against exact visibility, or stops.
    Measure(bool),
    /// Saves where the camera stands, the time and the parameters as a view of the open lab.
    SaveView,
    /// Goes back to a saved view of the open lab (its index in [`crate::Session::saved_views`]).
    RestoreView(usize),
    /// The views saved in an earlier run, as the platform kept them ([`crate::views_from_json`]),
    /// or why they cannot be read.
    ViewsKept(Result<Vec<(Lab, crate::kept::SavedView)>, String>),
    /// The platform could not keep the saved views (why).
    ViewsNotKept(String),
    /// Pins a pixel of the pictures for the inspector.
    Inspect([u32; 2]),
    CloseInspector,
    /// Check: the selected task on its public views, with hints.
    Check,
    /// Shows a view of the selected task's manifest (a failing view in Check's report).
    JumpToView(String),

    // What the platform reports.
    /// The student's files changed (a save natively, a rested edit in the page).
    FilesChanged,
    /// The student's files compiled (how long it took), or not: then the last good shaders
    /// keep drawing.
    Compiled(Result<Duration, Vec<Diagnostic>>),
    /// A frame's pictures arrived: which of them, and whether they are whole (a wipe's moving
    /// line brings only the parts on screen).
    Drawn {
        frame: u64,
        student: bool,
        reference: bool,
        whole: bool,
    },
    DrawFailed(String),
    /// The FLIP mean of a frame's pair, computed after its pictures.
    Difference {
        frame: u64,
        flip_mean: f32,
    },
    Inspected {
        pixel: [u32; 2],
        comparison: Result<Comparison, String>,
    },
    Checked {
        id: u64,
        result: Result<Box<TaskReport>, String>,
    },
    LabChecked(Vec<TaskReport>),
    /// How wrong `frame`'s pictures are, and their cost, or why they could not be measured.
    Measured {
        frame: u64,
        result: crate::MeasureResult,
    },
    /// The platform gave up on its work after this long (s), doing what is said (a shader
    /// that loops for very long): it starts anew without the student's shaders.
    Stalled {
        doing: &'static str,
        seconds: f64,
    },
    /// Grading the lab's live verdicts outlasted the platform's limit.
    CheckerStalled,
    /// The graphics device was lost (why) and a new one took over.
    DeviceLost(String),
}

/// What a difference picture's colours measure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heat {
    /// FLIP, with its mean.
    Flip(f32),
    /// Each pixel's largest channel difference, shown while the camera moves (FLIP takes as
    /// long as a frame).
    Colour,
}
