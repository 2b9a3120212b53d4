//! The students' workbench as one state, written once for the native app and the page: the
//! lab's tasks and the one selected, the compare mode, the animation's time, the lab's
//! switches and fly camera, where the student's shaders stand, each task's live verdict,
//! Check's report, and the pixel inspector.
//!
//! It has no window, no GPU and no threads. A [`Session`] changes only by an [`Event`] (what
//! the student did, or what the platform's work brought back) and asks for work by an
//! [`Effect`] (compile, render, check, inspect), which a driver carries out: the native app on
//! its worker threads, the page in its event loop. So what the workbench does after a sequence
//! of events is asserted here without a GPU, and both platforms behave the same because they
//! run the same code.

mod camera;
mod effect;
mod event;
mod files;
mod kept;
mod measurement;
mod session;
mod summary;

pub use camera::{DEGREES_PER_PIXEL, FlyCamera};
pub use effect::{Effect, Frame};
pub use event::{Event, Heat};
pub use files::{Files, REST, SETTLE};
pub use kept::{SavedView, from_json as views_from_json, to_json as views_to_json};
pub use measurement::{ACNE, Errors, MISSING, MeasureResult, Measurement, ShadowError, Truth};
pub use session::{
    Check, FLY_SPEED, Inspector, PICTURE, START_TIME, Session, SessionError, ShaderStatus, TIME_RANGE, TaskStatus,
};
pub use summary::{Mark, MeasuredSummary, Summary};
