//! Shader errors as values: file, line, column, message and a rendered excerpt.

use super::{Composed, SourceFile};
use codespan_reporting::diagnostic::{Diagnostic as Report, Label};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Which step rejected the shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The file could not be read (missing, too large, not UTF-8).
    Load,
    /// WGSL syntax, names and types (naga's front end).
    Parse,
    /// naga's validator: uniformity of types, entry point rules, ...
    Validate,
    /// The shader does not fit the pass: missing entry point, wrong binding.
    Interface,
    /// wgpu refused the shader module or the pipeline.
    Pipeline,
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Load => "load",
            Stage::Parse => "parse",
            Stage::Validate => "validation",
            Stage::Interface => "interface",
            Stage::Pipeline => "pipeline",
        })
    }
}

/// One shader error, located in the file the student edits.
///
/// `Display` gives the one-line `path:line:col: error: message` form that editors' problem
/// matchers and vim's quickfix parse; [`Diagnostic::rendered`] has the excerpt with carets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub path: PathBuf,
    /// 1-based.
    pub line: u32,
    /// 1-based, in characters.
    pub column: u32,
    pub stage: Stage,
    pub message: String,
    /// Multi-line report with the source excerpt, as naga/rustc print it.
    pub rendered: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: error: {}", self.path.display(), self.line, self.column, self.message)
    }
}

impl std::error::Error for Diagnostic {}

impl Diagnostic {
    /// An error about a file as a whole (it cannot be read): placed at 1:1.
    pub fn whole_file(path: &Path, stage: Stage, message: String) -> Self {
        Self::at(path, stage, message, 1, 1)
    }

    /// An error at a position found without a parser (e.g. the first byte that is not UTF-8).
    pub fn at(path: &Path, stage: Stage, message: String, line: u32, column: u32) -> Self {
        let rendered = format!("error: {message}\n  ┌─ {}:{line}:{column}\n", path.display());
        Self { path: path.to_owned(), line, column, stage, message, rendered }
    }

    /// Builds a diagnostic from labelled spans of a composed module. The first label that lands
    /// in a file is the primary one; when none does, `fallback` (a location the caller chose,
    /// such as the entry point's name) is used, and failing that the main file's first line.
    pub fn from_spans(
        composed: &Composed,
        stage: Stage,
        message: String,
        labels: &[(Range<usize>, String)],
        fallback: Option<(&Arc<SourceFile>, Range<usize>)>,
        notes: Vec<String>,
    ) -> Self {
        let mut located: Vec<(&Arc<SourceFile>, Range<usize>, &str)> = labels
            .iter()
            .filter_map(|(range, text)| composed.locate(range.clone()).map(|(f, r)| (f, r, text.as_str())))
            .collect();
        if located.is_empty() {
            let (file, range) = fallback.unwrap_or_else(|| (composed.main_file(), 0..0));
            located.push((file, range, ""));
        }
        // Prefer a label in a lab file over one in the renderer's own WGSL.
        if let Some(i) = located.iter().position(|(f, ..)| f.kind == super::SourceKind::Lab) {
            located.swap(0, i);
        }

        let mut files = SimpleFiles::new();
        let mut ids: Vec<(&Arc<SourceFile>, usize)> = Vec::new();
        let mut report_labels = Vec::new();
        for (k, (file, range, text)) in located.iter().enumerate() {
            let id = match ids.iter().find(|(f, _)| Arc::ptr_eq(f, file)) {
                Some((_, id)) => *id,
                None => {
                    let id = files.add(file.path.display().to_string(), file.text.clone());
                    ids.push((file, id));
                    id
                }
            };
            let label = if k == 0 { Label::primary(id, range.clone()) } else { Label::secondary(id, range.clone()) };
            report_labels.push(label.with_message(*text));
        }
        let report = Report::error().with_message(&message).with_labels(report_labels).with_notes(notes);
        let rendered = term::emit_into_string(&term::Config::default(), &files, &report)
            .unwrap_or_else(|e| format!("error: {message}\n(could not render excerpt: {e})\n"));

        let (file, range, _) = &located[0];
        let (line, column) = line_column(&file.text, range.start);
        Self { path: file.path.clone(), line, column, stage, message, rendered }
    }
}

/// 1-based line and character column of byte `offset` in `text`.
pub fn line_column(text: &str, offset: usize) -> (u32, u32) {
    let offset = offset.min(text.len());
    let offset = (0..=offset).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..offset].chars().count() + 1;
    (line as u32, column as u32)
}

/// The error and its chain of causes, joined: naga and wgpu put the useful part in `source()`.
pub fn error_chain(error: &dyn std::error::Error) -> String {
    let mut message = error.to_string();
    let mut cause = error.source();
    while let Some(e) = cause {
        let text = e.to_string();
        if !message.contains(&text) {
            message.push_str(": ");
            message.push_str(&text);
        }
        cause = e.source();
    }
    message
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_from_one_in_characters() {
        let text = "ab\ncdé\nf";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 4), (2, 2));
        assert_eq!(line_column(text, text.find('f').unwrap()), (3, 1));
        assert_eq!(line_column(text, 7), (2, 4), "column counts é once");
    }
}
