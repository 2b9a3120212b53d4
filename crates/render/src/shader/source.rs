//! WGSL source files and the folders students edit.

use super::Diagnostic;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest shader file read from disk; anything bigger is refused rather than parsed.
pub const MAX_SOURCE_BYTES: u64 = 1 << 20;

/// One WGSL file with the path diagnostics should name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceFile {
    pub path: PathBuf,
    pub text: String,
    pub kind: SourceKind,
}

/// Whether the file is the student's to edit or part of the renderer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceKind {
    Lab,
    Framework,
}

impl SourceFile {
    /// A file compiled into the renderer; `path` is relative to the workspace root.
    pub fn framework(path: &str, text: &str) -> Arc<Self> {
        Arc::new(Self { path: PathBuf::from(path), text: text.to_owned(), kind: SourceKind::Framework })
    }

    /// Reads a lab file, refusing missing, oversized and non-UTF-8 files with a diagnostic.
    pub fn read(path: &Path) -> Result<Arc<Self>, Diagnostic> {
        let fail = |message: String| Diagnostic::whole_file(path, super::Stage::Load, message);
        let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read file: {e}")))?;
        if !meta.is_file() {
            return Err(fail("not a regular file".to_owned()));
        }
        if meta.len() > MAX_SOURCE_BYTES {
            return Err(fail(format!("file is {} bytes; the limit is {MAX_SOURCE_BYTES}", meta.len())));
        }
        let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read file: {e}")))?;
        Self::from_bytes(path, bytes)
    }

    /// A lab file from bytes already read, refused unless they are text. Editors save text in
    /// more than one way: UTF-8 with a byte-order mark (Notepad's and VS Code's "UTF-8 with
    /// BOM") and UTF-16 with one (Notepad's "Unicode") are decoded like plain UTF-8, so the same
    /// code grades the same whatever saved it; line endings (CRLF, CR) are WGSL's business and
    /// stay as they are.
    pub fn from_bytes(path: &Path, bytes: Vec<u8>) -> Result<Arc<Self>, Diagnostic> {
        let fail = |message: String| Diagnostic::whole_file(path, super::Stage::Load, message);
        let bytes = match bytes.as_slice() {
            [0xef, 0xbb, 0xbf, rest @ ..] => rest.to_vec(),
            [0xff, 0xfe, rest @ ..] => utf16(rest, u16::from_le_bytes).map_err(fail)?.into_bytes(),
            [0xfe, 0xff, rest @ ..] => utf16(rest, u16::from_be_bytes).map_err(fail)?.into_bytes(),
            _ => bytes,
        };
        let text = String::from_utf8(bytes).map_err(|e| {
            let valid = e.utf8_error().valid_up_to();
            let before = std::str::from_utf8(&e.as_bytes()[..valid]).expect("valid up to here");
            let message = format!("not UTF-8 text (invalid byte 0x{:02x} at offset {valid})", e.as_bytes()[valid]);
            let (line, column) = super::diagnostic::line_column(before, before.len());
            Diagnostic::at(path, super::Stage::Load, message, line, column)
        })?;
        Ok(Arc::new(Self { path: path.to_owned(), text, kind: SourceKind::Lab }))
    }
}

/// UTF-16 text (after its byte-order mark) in the byte order `unit` reads.
fn utf16(bytes: &[u8], unit: fn([u8; 2]) -> u16) -> Result<String, String> {
    if !bytes.len().is_multiple_of(2) {
        return Err("UTF-16 text with an odd number of bytes".into());
    }
    let units = bytes.chunks_exact(2).map(|c| unit([c[0], c[1]]));
    char::decode_utf16(units)
        .collect::<Result<String, _>>()
        .map_err(|e| format!("not UTF-16 text (unpaired surrogate 0x{:04x})", e.unpaired_surrogate()))
}

/// The files of one lab as found in a folder laid out like `shaders/`: `<root>/<lab>/<file>`.
#[derive(Clone, Debug)]
pub struct ShaderSet {
    pub root: PathBuf,
    pub lab: String,
    files: Vec<Arc<SourceFile>>,
}

impl ShaderSet {
    /// Reads `names` from `<root>/<lab>/`. Every file that cannot be read yields its own
    /// diagnostic, so a student sees all of them at once.
    pub fn load(root: &Path, lab: &str, names: &[&str]) -> Result<Self, Vec<Diagnostic>> {
        let mut files = Vec::new();
        let mut errors = Vec::new();
        for name in names {
            match SourceFile::read(&root.join(lab).join(name)) {
                Ok(file) => files.push(file),
                Err(d) => errors.push(d),
            }
        }
        if errors.is_empty() { Ok(Self { root: root.to_owned(), lab: lab.to_owned(), files }) } else { Err(errors) }
    }

    /// A set made in memory (e.g. a reference with one task's functions swapped in).
    pub fn from_files(root: &Path, lab: &str, files: Vec<Arc<SourceFile>>) -> Self {
        Self { root: root.to_owned(), lab: lab.to_owned(), files }
    }

    /// A set from files' bytes (a pack's, a browser's storage), each decoded as a file on disk
    /// is ([`SourceFile::from_bytes`]); a file that cannot be decoded is a diagnostic.
    pub fn from_bytes(
        root: &Path,
        lab: &str,
        files: impl IntoIterator<Item = (PathBuf, Vec<u8>)>,
    ) -> Result<Self, Vec<Diagnostic>> {
        let mut decoded = Vec::new();
        let mut errors = Vec::new();
        for (path, bytes) in files {
            match SourceFile::from_bytes(&path, bytes) {
                Ok(file) => decoded.push(file),
                Err(d) => errors.push(d),
            }
        }
        if errors.is_empty() { Ok(Self::from_files(root, lab, decoded)) } else { Err(errors) }
    }

    /// The file called `name` (e.g. `shadow.wgsl`).
    pub fn get(&self, name: &str) -> Option<&Arc<SourceFile>> {
        self.files.iter().find(|f| f.path.file_name().is_some_and(|n| n == name))
    }

    pub fn files(&self) -> &[Arc<SourceFile>] {
        &self.files
    }
}

/// One file of a module, in composition order: how a lab says what its modules are made of.
#[derive(Clone, Copy, Debug)]
pub enum Source {
    /// A file the student edits, by its name in the lab's folder.
    Student(&'static str),
    /// The renderer's own WGSL, compiled in; its path names it in diagnostics.
    Framework { path: &'static str, text: &'static str },
}
