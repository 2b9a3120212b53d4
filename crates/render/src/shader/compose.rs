//! Several WGSL files joined into one module, remembering where each came from.
//!
//! WGSL has no `#include`, so a pass's module is its files concatenated. naga reports byte
//! spans in the joined text; [`Composed::locate`] maps them back to the file and offset the
//! student sees, which is how every diagnostic points into the right file.

use super::diagnostic::line_column;
use super::{Diagnostic, SourceFile, Stage};
use codespan_reporting::diagnostic::{Diagnostic as Report, Label};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;
use std::ops::Range;
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct Composed {
    pub source: String,
    pieces: Vec<(Arc<SourceFile>, Range<usize>)>,
}

impl Composed {
    pub fn new(files: &[Arc<SourceFile>]) -> Self {
        let mut source = String::new();
        let mut pieces = Vec::new();
        for file in files {
            let start = source.len();
            source.push_str(&file.text);
            pieces.push((Arc::clone(file), start..source.len()));
            source.push('\n');
        }
        Self { source, pieces }
    }

    /// The file holding the composed byte `range` and the range within that file. A range
    /// that runs past its file's end is clipped to it.
    pub fn locate(&self, range: Range<usize>) -> Option<(&Arc<SourceFile>, Range<usize>)> {
        self.pieces.iter().find(|(_, r)| r.start <= range.start && range.start <= r.end).map(|(f, r)| {
            let start = range.start - r.start;
            let end = range.end.min(r.end).max(range.start) - r.start;
            (f, start..end)
        })
    }

    /// Where `fn name` is defined, for errors naga reports without a span.
    pub fn find_function(&self, name: &str) -> Option<(&Arc<SourceFile>, Range<usize>)> {
        self.pieces.iter().find_map(|(file, _)| find_fn(&file.text, name).map(|at| (file, at..at + name.len())))
    }

    /// The last lab file (the one holding the student's entry points), or the last file
    /// when all are the renderer's own.
    pub fn main_file(&self) -> &Arc<SourceFile> {
        let files = || self.pieces.iter().rev().map(|(f, _)| f);
        files()
            .find(|f| f.kind == super::SourceKind::Lab)
            .or_else(|| files().next())
            .expect("a composed module has at least one file")
    }

    /// A diagnostic from labelled spans of this module, placed in the files they fall in. The first label that lands
    /// in a file is the primary one; when none does, `fallback` (a location the caller chose,
    /// such as the entry point's name) is used, and failing that the main file's first line.
    pub fn diagnostic(
        &self,
        stage: Stage,
        message: String,
        labels: &[(Range<usize>, String)],
        fallback: Option<(&Arc<SourceFile>, Range<usize>)>,
        notes: Vec<String>,
    ) -> Diagnostic {
        let mut located: Vec<(&Arc<SourceFile>, Range<usize>, &str)> = labels
            .iter()
            .filter_map(|(range, text)| self.locate(range.clone()).map(|(f, r)| (f, r, text.as_str())))
            .collect();
        if located.is_empty() {
            let (file, range) = fallback.unwrap_or_else(|| (self.main_file(), 0..0));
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
        Diagnostic { path: file.path.clone(), line, column, stage, message, rendered }
    }
}

/// Byte offset of the name in `fn name(`, skipping comments naively but safely.
fn find_fn(text: &str, name: &str) -> Option<usize> {
    let mut search = 0;
    while let Some(found) = text[search..].find("fn ") {
        let at = search + found;
        let rest = text[at + 3..].trim_start();
        let name_at = text.len() - rest.len();
        let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
        let commented = text[line_start..at].contains("//");
        if !commented
            && rest.starts_with(name)
            && rest[name.len()..].trim_start().starts_with(['(', '<'])
            && (at == 0 || !text[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_'))
        {
            return Some(name_at);
        }
        search = at + 3;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader::SourceKind;
    use std::path::PathBuf;

    fn file(name: &str, text: &str) -> Arc<SourceFile> {
        Arc::new(SourceFile { path: PathBuf::from(name), text: text.to_owned(), kind: SourceKind::Lab })
    }

    #[test]
    fn spans_map_back_to_their_file() {
        let composed = Composed::new(&[file("a.wgsl", "const A = 1;"), file("b.wgsl", "fn f() {}\nfn g() {}")]);
        let b_start = composed.source.find("fn f").unwrap();
        let (f, r) = composed.locate(b_start + 10..b_start + 14).unwrap();
        assert_eq!(f.path, PathBuf::from("b.wgsl"));
        assert_eq!(&f.text[r], "fn g");
        let (f, r) = composed.locate(0..5).unwrap();
        assert_eq!((f.path.to_str().unwrap(), r), ("a.wgsl", 0..5));
    }

    #[test]
    fn finds_functions_but_not_in_comments() {
        let text = "// fn fs_main() is below\nfn fs_mainly() {}\nfn  fs_main () {}";
        assert_eq!(find_fn(text, "fs_main"), text.rfind("fs_main"));
        assert_eq!(find_fn(text, "nothing"), None);
    }
}
