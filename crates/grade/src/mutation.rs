//! The mutation suite: known-wrong and valid variants of each task's functions, in
//! `tasks/mutations/<task-id>/*.wgsl`. Each file holds the replacement function(s) and starts
//! with `// wrong: <hint>` or `// valid: <why>`. The grader uses the wrong ones as hints (a
//! student whose picture matches a known mistake is told its name); the tests grade all of
//! them and check every verdict.

use crate::FileError;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Expect {
    /// A known mistake, with the hint a student gets when their render matches it.
    Wrong { hint: String },
    /// A correct alternative, with what makes it different.
    Valid { why: String },
}

#[derive(Debug, thiserror::Error)]
pub enum MutationError {
    #[error(transparent)]
    Unreadable(#[from] FileError),
    #[error("{}: the first line must be `// wrong: <hint>` or `// valid: <why>`", .0.display())]
    FirstLine(PathBuf),
}

#[derive(Clone, Debug)]
pub struct Mutation {
    pub task: String,
    pub name: String,
    pub path: PathBuf,
    pub expect: Expect,
    pub text: String,
}

/// One mutation file of `task`, read from `path`.
pub fn parse(task: &str, path: &Path, text: &str) -> Result<Mutation, MutationError> {
    let first = text.lines().next().unwrap_or_default();
    let expect = if let Some(hint) = first.strip_prefix("// wrong:") {
        Expect::Wrong { hint: hint.trim().to_owned() }
    } else if let Some(why) = first.strip_prefix("// valid:") {
        Expect::Valid { why: why.trim().to_owned() }
    } else {
        return Err(MutationError::FirstLine(path.to_owned()));
    };
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    Ok(Mutation { task: task.to_owned(), name, path: path.to_owned(), expect, text: text.to_owned() })
}

/// All mutations of `task`, sorted by file name. A missing folder means none.
pub fn load(tasks_dir: &Path, task: &str) -> Result<Vec<Mutation>, MutationError> {
    let dir = tasks_dir.join("mutations").join(task);
    let Ok(entries) = std::fs::read_dir(&dir) else { return Ok(Vec::new()) };
    let mut mutations = Vec::new();
    for entry in entries {
        let path = entry.map_err(FileError::at(&dir))?.path();
        if path.extension().is_none_or(|e| e != "wgsl") {
            continue;
        }
        let text = std::fs::read_to_string(&path).map_err(FileError::at(&path))?;
        mutations.push(parse(task, &path, &text)?);
    }
    mutations.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(mutations)
}
