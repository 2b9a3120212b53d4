//! shadelab's grader: renders each task with a submission's shaders and with the reference,
//! compares the images, and reports a verdict per task with figures, feedback and hints.
//!
//! [`manifest`] (tasks/*.json) → [`submission`] (safe reading) → [`check`] (what a view is
//! judged from, and how) → [`grader`] (rendering, caching, hints) → [`metric`] (FLIP) →
//! [`report`] (table, JSON, images).

pub mod archive;
pub mod batch;
pub mod bundle;
pub mod cache;
pub mod check;
pub mod class;
mod format;
pub mod grader;
pub mod gradescope;
pub mod manifest;
pub mod metric;
pub mod mutation;
pub mod polled;
pub mod reference;
pub mod report;
pub mod results;
pub mod submission;
pub mod zip;

pub use grader::{GradeOptions, Grader, Keep};

/// A file or folder that could not be read or written, with its path.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct FileError {
    pub path: std::path::PathBuf,
    pub source: std::io::Error,
}

impl FileError {
    /// For `map_err`: the error of an operation on `path`.
    pub fn at(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> FileError + '_ {
        move |source| FileError { path: path.to_owned(), source }
    }
}

/// Copies the folder tree `from` into `to`, file by file (a link to a file is copied as the
/// file; a link to a folder is not entered).
pub fn copy_dir(from: &std::path::Path, to: &std::path::Path) -> Result<(), FileError> {
    std::fs::create_dir_all(to).map_err(FileError::at(to))?;
    for entry in std::fs::read_dir(from).map_err(FileError::at(from))? {
        let entry = entry.map_err(FileError::at(from))?;
        let (source, target) = (entry.path(), to.join(entry.file_name()));
        if entry.file_type().map_err(FileError::at(&source))?.is_dir() {
            copy_dir(&source, &target)?;
        } else {
            std::fs::copy(&source, &target).map_err(FileError::at(&source))?;
        }
    }
    Ok(())
}
pub use report::Report;
pub use submission::Submission;
