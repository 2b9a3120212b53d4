//! Bounds on input that would otherwise exhaust the stack of the thread that checks it.
//!
//! naga's WGSL front end limits nesting (parentheses, blocks) but lowers a chain of binary
//! operators recursively, one frame per operator: `1.0 + 1.0 + ...` with 100 000 terms
//! overflows an 8 MiB stack in a release build and 4 000 terms a 2 MiB one (a test thread's,
//! or the workbench's worker's) in a debug build. A stack overflow aborts the process, so the
//! statement is refused before naga sees it.

use super::{Diagnostic, SourceFile, Stage, line_column};

/// Operator characters one statement may hold: two orders of magnitude more than any shader
/// of the lab needs, half of what a debug build survives on a 2 MiB stack (with 95 levels of
/// parentheses on top).
pub const MAX_OPERATORS_PER_STATEMENT: usize = 1000;

const OPERATORS: &[u8] = b"+-*/%&|^<>!=~";

/// The first statement of `file` with more than [`MAX_OPERATORS_PER_STATEMENT`] operators.
pub fn check_statement_sizes(file: &SourceFile) -> Result<(), Diagnostic> {
    let bytes = file.text.as_bytes();
    let (mut start, mut operators, mut i) = (0, 0, 0);
    while i < bytes.len() {
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b';' | b'{' | b'}' => {
                start = i + 1;
                operators = 0;
            }
            c if OPERATORS.contains(&c) => {
                operators += 1;
                if operators > MAX_OPERATORS_PER_STATEMENT {
                    let first = start + file.text[start..].len() - file.text[start..].trim_start().len();
                    let (line, column) = line_column(&file.text, first);
                    let message = format!(
                        "this statement has more than {MAX_OPERATORS_PER_STATEMENT} operators, the most shadelab \
                         accepts in one statement: split it into several `let`s"
                    );
                    return Err(Diagnostic::at(&file.path, Stage::Parse, message, line, column));
                }
            }
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn file(text: String) -> SourceFile {
        SourceFile { path: PathBuf::from("s.wgsl"), text, kind: super::super::SourceKind::Lab }
    }

    #[test]
    fn a_long_chain_is_refused_at_its_statement_and_a_split_one_is_not() {
        let long = format!(
            "fn f() -> f32 {{\n    let a = 1.0;\n    let x = 1.0{};\n    return x;\n}}\n",
            " + 1.0".repeat(1001)
        );
        let d = check_statement_sizes(&file(long)).unwrap_err();
        assert_eq!((d.line, d.column), (3, 5), "{d}");
        let split = format!(
            "fn f() -> f32 {{\n    let x = 1.0{};\n    let y = x{};\n    return y;\n}}\n",
            " + 1.0".repeat(900),
            " + 1.0".repeat(900)
        );
        assert!(check_statement_sizes(&file(split)).is_ok());
        let commented = format!("// {}\nfn f() {{}}\n", "+".repeat(5000));
        assert!(check_statement_sizes(&file(commented)).is_ok());
    }
}
