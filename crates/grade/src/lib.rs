//! shadelab's grader: renders each task with a submission's shaders and with the reference,
//! compares the images, and reports a verdict per task with figures, feedback and hints.
//!
//! [`manifest`] (tasks/*.json) → [`submission`] (safe reading) → [`grader`] (isolation,
//! rendering, caching) → [`metric`] (FLIP) → [`report`] (table, JSON, images).

pub mod batch;
pub mod cache;
pub mod grader;
pub mod manifest;
pub mod metric;
pub mod mutation;
pub mod report;
pub mod submission;

pub use grader::{GradeOptions, Grader};
pub use report::Report;
pub use submission::Submission;
