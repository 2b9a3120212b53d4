//! Reading a submission folder that nobody vouches for.
//!
//! Only the lab files the grader knows are read, each by a path built from the submission's
//! root and fixed names (never from the submission's own listing), and each is refused when it
//! is a symbolic link (or sits under one), is not a regular file, is larger than
//! [`MAX_FILE_BYTES`], or is not UTF-8. Every refusal is a per-file diagnostic; nothing outside
//! the folder is ever opened.

use crate::FileError;
use shadelab_render::Lab;
use shadelab_render::shader::{Diagnostic, ShaderSet, SourceFile, Stage};
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// Largest shader file accepted from a submission.
pub const MAX_FILE_BYTES: u64 = 256 * 1024;

/// Why a submission cannot be graded at all (a file in it that cannot be read fails only the
/// tasks that need it, with a [`Diagnostic`]).
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    #[error(transparent)]
    Unreadable(#[from] FileError),
    #[error("{} is not a folder", .0.display())]
    NotAFolder(PathBuf),
}

#[derive(Clone, Debug)]
pub struct Submission {
    root: PathBuf,
}

impl Submission {
    /// Opens `root` (which may itself be given through a link by the instructor).
    pub fn open(root: &Path) -> Result<Self, OpenError> {
        let meta = std::fs::metadata(root).map_err(FileError::at(root))?;
        if !meta.is_dir() {
            return Err(OpenError::NotAFolder(root.to_owned()));
        }
        let root = root.canonicalize().map_err(FileError::at(root))?;
        Ok(Self { root })
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// `<root>/<lab>/<name>`, read under the rules above.
    pub fn file(&self, lab: Lab, name: &str) -> Result<Arc<SourceFile>, Diagnostic> {
        let relative = Path::new(lab.name()).join(name);
        let path = self.root.join(&relative);
        let refuse = |message: String| Diagnostic::whole_file(&path, Stage::Load, message);
        if relative.components().any(|c| !matches!(c, Component::Normal(_))) {
            return Err(refuse("not a plain relative path".into()));
        }
        // Every component from the root down must be a real folder or, at the end, a file.
        let mut walked = self.root.clone();
        for (k, component) in relative.components().enumerate() {
            walked.push(component);
            let last = k + 1 == relative.components().count();
            let meta = match std::fs::symlink_metadata(&walked) {
                Ok(meta) => meta,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    return Err(refuse("missing from the submission".into()));
                }
                Err(e) => return Err(refuse(format!("cannot read: {e}"))),
            };
            if meta.file_type().is_symlink() {
                return Err(refuse(format!(
                    "{} is a symbolic link; submissions must hold plain files",
                    walked.display()
                )));
            }
            if last && !meta.is_file() {
                return Err(refuse("is not a regular file".into()));
            }
            if !last && !meta.is_dir() {
                return Err(refuse(format!("{} is not a folder", walked.display())));
            }
            if last && meta.len() > MAX_FILE_BYTES {
                return Err(refuse(format!("is {} bytes; the limit is {MAX_FILE_BYTES}", meta.len())));
            }
        }
        let bytes = read_at_most(&path, MAX_FILE_BYTES).map_err(|e| refuse(format!("cannot read: {e}")))?;
        SourceFile::from_bytes(&path, bytes)
    }

    /// All of a lab's files, or the diagnostics of every one that could not be read.
    pub fn shader_set(&self, lab: Lab) -> Result<ShaderSet, Vec<Diagnostic>> {
        let (files, errors): (Vec<_>, Vec<_>) =
            lab.files().iter().map(|name| self.file(lab, name)).partition(Result::is_ok);
        if errors.is_empty() {
            Ok(ShaderSet::from_files(&self.root, lab.name(), files.into_iter().map(Result::unwrap).collect()))
        } else {
            Err(errors.into_iter().map(Result::unwrap_err).collect())
        }
    }
}

/// Reads a file, refusing to read more than `limit` bytes even if it grows while being read.
fn read_at_most(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::other(format!("larger than {limit} bytes")));
    }
    Ok(bytes)
}
