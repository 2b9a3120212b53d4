//! Shader loading: WGSL files from a lab folder, composed into modules, validated with naga,
//! and every error turned into a [`Diagnostic`] that points into the student's file.

mod check;
mod compose;
mod diagnostic;
mod items;
mod limits;
mod source;

pub use check::{Binding, BindingKind, CheckedModule, ModuleSpec, Resource, check};
pub use compose::Composed;
pub use diagnostic::{Diagnostic, Stage, line_column};
pub use items::{Item, ItemKind, NamedText, SpliceError, items, splice, splice_files, token_ranges};
pub use limits::MAX_OPERATORS_PER_STATEMENT;
pub use source::{MAX_SOURCE_BYTES, ShaderSet, Source, SourceFile, SourceKind};
