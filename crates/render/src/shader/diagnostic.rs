//! Shader errors as values: file, line, column, message and a rendered excerpt.

use std::fmt;
use std::path::{Path, PathBuf};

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
    /// `diagnostics` on one line, each in its [`Display`](fmt::Display) form, `; ` between.
    pub fn one_line(diagnostics: &[Diagnostic]) -> String {
        diagnostics.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")
    }

    /// An error about a file as a whole (it cannot be read): placed at 1:1.
    pub fn whole_file(path: &Path, stage: Stage, message: String) -> Self {
        Self::at(path, stage, message, 1, 1)
    }

    /// An error at a position found without a parser (e.g. the first byte that is not UTF-8).
    pub fn at(path: &Path, stage: Stage, message: String, line: u32, column: u32) -> Self {
        let rendered = format!("error: {message}\n  ┌─ {}:{line}:{column}\n", path.display());
        Self { path: path.to_owned(), line, column, stage, message, rendered }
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
