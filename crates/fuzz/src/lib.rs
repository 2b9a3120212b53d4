//! shadelab's fuzzers, behind the `shadelab-fuzz` command.
//!
//! - [`shaders`]: lab files mutated the way students break them, through read, parse,
//!   validation, the interface check, pipeline creation and a render.
//! - [`data`]: scene and task manifests mutated the way an instructor's edits go wrong (wrong
//!   types, missing and extra fields, extreme numbers, huge arrays, broken text), through the
//!   loaders: every one must be refused with a message naming the file and the field, or load.

pub mod data;
pub mod shaders;
