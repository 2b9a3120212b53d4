//! The top-level items of a WGSL file, found by scanning the text rather than parsing it, so
//! that a file with errors elsewhere still yields its functions. This is how one task's code
//! is swapped between a student's file and the reference: see [`splice`].

use std::ops::Range;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    Function,
    Const,
    Struct,
    /// `var`, `override`, `alias`, `const_assert`, `enable`, ...
    Other,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Item {
    pub kind: ItemKind,
    pub name: String,
    /// Byte range from the item's first attribute or keyword to its closing `}` or `;`.
    pub range: Range<usize>,
}

/// Replaces each of `functions` in `reference` by the student's definition of it, and adds
/// the student's own helpers (functions and constants the reference does not define), so the
/// result is the reference with exactly the student's code for one task.
pub fn splice(reference: &str, student: &str, functions: &[&str]) -> Result<String, String> {
    let theirs = items(student);
    let ours = items(reference);
    let find =
        |items: &[Item], name: &str| items.iter().find(|i| i.kind == ItemKind::Function && i.name == name).cloned();
    let mut replacements: Vec<(Range<usize>, &str)> = Vec::new();
    for name in functions {
        let student_fn = find(&theirs, name).ok_or_else(|| format!("`fn {name}` is missing from the file"))?;
        let reference_fn = find(&ours, name).ok_or_else(|| format!("the reference has no `fn {name}`"))?;
        replacements.push((reference_fn.range, &student[student_fn.range]));
    }
    replacements.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut out = reference.to_owned();
    for (range, text) in replacements {
        out.replace_range(range, text);
    }
    let helpers: Vec<&Item> = theirs
        .iter()
        .filter(|i| matches!(i.kind, ItemKind::Function | ItemKind::Const))
        .filter(|i| !functions.contains(&i.name.as_str()))
        .filter(|i| !ours.iter().any(|o| o.name == i.name))
        .collect();
    for helper in helpers {
        out.push_str("\n\n");
        out.push_str(&student[helper.range.clone()]);
    }
    out.push('\n');
    Ok(out)
}

/// The top-level items of `text`, in order. Comments are skipped; unbalanced braces end the
/// scan at the end of the text rather than failing.
pub fn items(text: &str) -> Vec<Item> {
    let tokens = tokens(text);
    let mut items = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let start = tokens[i].range.start;
        // Attributes: `@name` or `@name(...)`.
        while i < tokens.len() && tokens[i].text == "@" {
            i += 2;
            if i < tokens.len() && tokens[i].text == "(" {
                i = skip_group(&tokens, i, "(", ")");
            }
        }
        let Some(keyword) = tokens.get(i) else { break };
        let kind = match keyword.text {
            "fn" => ItemKind::Function,
            "const" => ItemKind::Const,
            "struct" => ItemKind::Struct,
            _ => ItemKind::Other,
        };
        // The name follows the keyword, after a template list (`var<uniform> camera`).
        let mut n = i + 1;
        if tokens.get(n).is_some_and(|t| t.text == "<") {
            n = skip_group(&tokens, n, "<", ">");
        }
        let name = tokens.get(n).map_or(String::new(), |t| t.text.to_owned());
        // An item ends at its body's closing brace (fn, struct) or at `;` at depth 0.
        let mut j = i;
        let end = loop {
            match tokens.get(j) {
                None => break text.len(),
                Some(t) if t.text == "{" && matches!(kind, ItemKind::Function | ItemKind::Struct) => {
                    let after = skip_group(&tokens, j, "{", "}");
                    // A struct may be followed by a stray `;`.
                    break tokens.get(after - 1).map_or(text.len(), |t| t.range.end);
                }
                Some(t) if t.text == ";" => break t.range.end,
                Some(t) if t.text == "{" => j = skip_group(&tokens, j, "{", "}"),
                Some(t) if t.text == "(" => j = skip_group(&tokens, j, "(", ")"),
                Some(_) => j += 1,
            }
        };
        items.push(Item { kind, name, range: start..end });
        i = tokens.iter().position(|t| t.range.start >= end).unwrap_or(tokens.len());
    }
    items
}

struct Token<'a> {
    text: &'a str,
    range: Range<usize>,
}

/// Index just past the group opened at `open_at`.
fn skip_group(tokens: &[Token], open_at: usize, open: &str, close: &str) -> usize {
    let mut depth = 0usize;
    for (k, t) in tokens.iter().enumerate().skip(open_at) {
        if t.text == open {
            depth += 1;
        } else if t.text == close {
            depth -= 1;
            if depth == 0 {
                return k + 1;
            }
        }
    }
    tokens.len()
}

/// Byte ranges of the tokens of `text` (see [`tokens`]), for tools that edit WGSL by token.
pub(crate) fn token_ranges(text: &str) -> Vec<Range<usize>> {
    tokens(text).into_iter().map(|t| t.range).collect()
}

/// Identifiers/numbers as one token each, punctuation one character each, comments dropped.
fn tokens(text: &str) -> Vec<Token<'_>> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if text[i..].starts_with("//") {
            i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
        } else if text[i..].starts_with("/*") {
            // WGSL block comments nest.
            let mut depth = 0;
            while i < bytes.len() {
                if text[i..].starts_with("/*") {
                    depth += 1;
                    i += 2;
                } else if text[i..].starts_with("*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c.is_ascii_alphanumeric() || c == b'_' || c >= 0x80 {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_' || bytes[i] >= 0x80) {
                i += 1;
            }
            out.push(Token { text: &text[start..i], range: start..i });
        } else {
            out.push(Token { text: &text[i..i + 1], range: i..i + 1 });
            i += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "// header\n@group(0) @binding(0) var<uniform> camera: Camera;\n\
        struct S { a: f32, }\nconst K = 2.0;\n/* fn not_this() { } */\n\
        @fragment\nfn main(in: S) -> @location(0) vec4<f32> { if true { return vec4<f32>(K); } return vec4<f32>(); }\n\
        fn task(x: f32) -> f32 { return x * K; }\n";

    #[test]
    fn finds_items_with_their_attributes_and_bodies() {
        let found = items(FILE);
        let names: Vec<_> = found.iter().map(|i| (i.kind, i.name.as_str())).collect();
        assert_eq!(
            names,
            [
                (ItemKind::Other, "camera"),
                (ItemKind::Struct, "S"),
                (ItemKind::Const, "K"),
                (ItemKind::Function, "main"),
                (ItemKind::Function, "task")
            ]
        );
        let main = &found[3];
        assert!(FILE[main.range.clone()].starts_with("@fragment\nfn main"));
        assert!(FILE[main.range.clone()].ends_with("return vec4<f32>(); }"));
    }

    #[test]
    fn splice_takes_the_students_task_and_helpers_only() {
        let student = "fn task(x: f32) -> f32 { return helper(x); }\nfn helper(x: f32) -> f32 { return x; }\n\
                       fn main() { broken syntax here }\n";
        let spliced = splice(FILE, student, &["task"]).unwrap();
        assert!(spliced.contains("fn task(x: f32) -> f32 { return helper(x); }"));
        assert!(spliced.contains("fn helper(x: f32)"));
        assert!(!spliced.contains("broken syntax"), "the student's other functions stay out");
        assert!(spliced.contains("return vec4<f32>(K)"), "the reference's main stays");
        assert!(splice(FILE, "fn other() {}", &["task"]).unwrap_err().contains("fn task"));
    }
}
