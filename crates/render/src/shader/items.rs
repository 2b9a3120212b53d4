//! The top-level items of a WGSL file, found by scanning the text rather than parsing it, so
//! that a file with errors elsewhere still yields its functions. This is how one task's code
//! is swapped between a student's file and the reference: see [`splice`].

use std::ops::Range;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    Function,
    Const,
    Struct,
    Alias,
    Override,
    /// `var<private>`, `var<uniform>`, textures, samplers...
    Var,
    /// `enable`, `requires`, `diagnostic`, `const_assert`: no name.
    Directive,
    /// Anything else (a stray token): its first word as the name.
    Other,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Item {
    pub kind: ItemKind,
    pub name: String,
    /// Byte range from the item's first attribute or keyword to its closing `}` or `;`.
    pub range: Range<usize>,
}

/// One WGSL file by its name in the lab folder (e.g. `shadow.wgsl`), or a framework file by
/// its path.
#[derive(Clone, Copy, Debug)]
pub struct NamedText<'a> {
    pub name: &'a str,
    pub text: &'a str,
}

/// Why one task's code cannot be taken out of a student's files.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SpliceError {
    #[error("`fn {function}` is missing from {file}")]
    Missing { function: String, file: String },
    #[error("the reference has no `fn {function}`")]
    NotInReference { function: String },
    #[error(
        "`{name}` in {file} is also declared by the lab's framework ({framework}), which every \
         program of the lab includes: give yours another name"
    )]
    Clash { name: String, file: String, framework: String },
}

/// The reference with exactly the student's code for one task: each of `functions` replaced
/// by the student's definition (looked for in `task_file` first, then in the lab's other
/// files), plus every item the student declared that those functions use, directly or
/// through each other — helper functions, structs, aliases, constants, overrides,
/// `var<private>`s — and that the reference lacks. Each helper goes into the reference file
/// named like the student's file that declares it. Names the reference declares keep the
/// reference's meaning (the lab's framework, other tasks' functions), so no other task's code
/// comes from the student; names the framework files (`framework`, compiled into every
/// module) declare cannot be the student's and are a [`SpliceError::Clash`]. Returns the new
/// texts of `reference`, in order.
pub fn splice_files(
    reference: &[NamedText],
    student: &[NamedText],
    framework: &[NamedText],
    task_file: &str,
    functions: &[&str],
) -> Result<Vec<String>, SpliceError> {
    let theirs: Vec<(usize, Item)> =
        student.iter().enumerate().flat_map(|(k, f)| items(f.text).into_iter().map(move |i| (k, i))).collect();
    let ours: Vec<Vec<Item>> = reference.iter().map(|f| items(f.text)).collect();
    let declared_by_reference = |name: &str| ours.iter().flatten().any(|i| i.name == name);
    let framework_items: Vec<Vec<Item>> = framework.iter().map(|f| items(f.text)).collect();
    let framework_declaring = |name: &str| {
        framework.iter().zip(&framework_items).find(|(_, items)| items.iter().any(|i| i.name == name)).map(|(f, _)| f)
    };
    let task_index = reference.iter().position(|f| f.name == task_file);
    // The student's task functions, from their task file if it has them.
    let mut order: Vec<usize> = (0..student.len()).collect();
    order.sort_by_key(|&k| student[k].name != task_file);
    let mut replacements: Vec<Vec<(Range<usize>, String)>> = vec![Vec::new(); reference.len()];
    let mut wanted: Vec<String> = Vec::new();
    for name in functions {
        let found = order
            .iter()
            .find_map(|&k| theirs.iter().find(|(f, i)| *f == k && i.kind == ItemKind::Function && i.name == *name));
        let Some((k, student_fn)) = found else {
            return Err(SpliceError::Missing { function: (*name).to_owned(), file: task_file.to_owned() });
        };
        let (file, reference_fn) = ours
            .iter()
            .enumerate()
            .find_map(|(f, items)| {
                items.iter().find(|i| i.kind == ItemKind::Function && i.name == *name).map(|i| (f, i))
            })
            .ok_or_else(|| SpliceError::NotInReference { function: (*name).to_owned() })?;
        let text = &student[*k].text[student_fn.range.clone()];
        wanted.extend(identifiers(text));
        replacements[file].push((reference_fn.range.clone(), text.to_owned()));
    }
    // Everything the task functions reach that only the student declares.
    let mut carried: Vec<&(usize, Item)> = Vec::new();
    let mut seen: Vec<String> = functions.iter().map(|f| (*f).to_owned()).collect();
    while let Some(name) = wanted.pop() {
        if seen.contains(&name) {
            continue;
        }
        seen.push(name.clone());
        let Some(item) = theirs.iter().find(|(_, i)| i.name == name && i.kind != ItemKind::Directive) else {
            continue;
        };
        if let Some(f) = framework_declaring(&name) {
            return Err(SpliceError::Clash {
                name,
                file: student[item.0].name.to_owned(),
                framework: f.name.to_owned(),
            });
        }
        if declared_by_reference(&name) {
            continue;
        }
        wanted.extend(identifiers(&student[item.0].text[item.1.range.clone()]));
        carried.push(item);
    }
    let mut out: Vec<String> = Vec::with_capacity(reference.len());
    for (k, file) in reference.iter().enumerate() {
        let mut text = file.text.to_owned();
        let mut edits = std::mem::take(&mut replacements[k]);
        edits.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
        for (range, with) in edits {
            text.replace_range(range, &with);
        }
        for (from, item) in carried.iter().map(|(f, i)| (*f, i)) {
            let home = reference.iter().position(|r| r.name == student[from].name).or(task_index);
            if home == Some(k) {
                text.push_str("\n\n");
                text.push_str(&student[from].text[item.range.clone()]);
            }
        }
        text.push('\n');
        out.push(text);
    }
    Ok(out)
}

/// [`splice_files`] for a lab of one file and no framework files.
pub fn splice(reference: &str, student: &str, functions: &[&str]) -> Result<String, SpliceError> {
    let file = |text| [NamedText { name: "lab.wgsl", text }];
    let mut files = splice_files(&file(reference), &file(student), &[], "lab.wgsl", functions)?;
    Ok(files.remove(0))
}

/// The names an item's text uses: identifiers, less those after a `.` (members and swizzles).
fn identifiers(text: &str) -> Vec<String> {
    let tokens = tokens(text);
    tokens
        .iter()
        .enumerate()
        .filter(|(k, t)| {
            let first = t.text.as_bytes()[0];
            (first.is_ascii_alphabetic() || first == b'_' || first >= 0x80) && !(*k > 0 && tokens[k - 1].text == ".")
        })
        .map(|(_, t)| t.text.to_owned())
        .collect()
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
            "alias" => ItemKind::Alias,
            "override" => ItemKind::Override,
            "var" => ItemKind::Var,
            "enable" | "requires" | "diagnostic" | "const_assert" => ItemKind::Directive,
            _ => ItemKind::Other,
        };
        // The name follows the keyword, after a template list (`var<uniform> camera`).
        let mut n = i + 1;
        if tokens.get(n).is_some_and(|t| t.text == "<") {
            n = skip_group(&tokens, n, "<", ">");
        }
        let name = match kind {
            ItemKind::Directive => String::new(),
            _ => tokens.get(n).map_or(String::new(), |t| t.text.to_owned()),
        };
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

/// Byte ranges of the tokens of `text` (the scanner's tokens: comments skipped), for tools that edit WGSL by token.
pub fn token_ranges(text: &str) -> Vec<Range<usize>> {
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
                (ItemKind::Var, "camera"),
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
        assert!(matches!(splice(FILE, "fn other() {}", &["task"]), Err(SpliceError::Missing { .. })));
    }

    #[test]
    fn splice_carries_every_kind_of_item_the_task_reaches_and_nothing_else() {
        let student = "alias Coord = vec3<f32>;\nstruct Taps { n: i32, w: f32, }\nconst SCALE: f32 = 0.5;\n\
                       override STRENGTH: f32 = 1.0;\nvar<private> scratch: f32;\n\
                       fn task(x: f32) -> f32 { let c: Coord = Coord(x); return weigh(Taps(1, c.x)); }\n\
                       fn weigh(t: Taps) -> f32 { scratch = t.w; return scratch * SCALE * STRENGTH * K; }\n\
                       fn unused() -> f32 { broken( }\n";
        let spliced = splice(FILE, student, &["task"]).unwrap();
        for wanted in
            ["alias Coord", "struct Taps", "const SCALE", "override STRENGTH", "var<private> scratch", "fn weigh"]
        {
            assert!(spliced.contains(wanted), "{wanted} is carried:\n{spliced}");
        }
        assert!(!spliced.contains("fn unused"), "an item the task does not reach stays out");
        assert_eq!(spliced.matches("const K").count(), 1, "the reference's own K is kept, not doubled");
        assert!(!spliced.contains("n: i32") || spliced.contains("struct Taps"));
    }

    #[test]
    fn helpers_go_to_the_file_that_declares_them_and_framework_names_clash() {
        let reference = [
            NamedText { name: "a.wgsl", text: "fn task() -> f32 { return 0.0; }\n" },
            NamedText { name: "b.wgsl", text: "fn other() -> f32 { return 1.0; }\n" },
        ];
        let student = [
            NamedText { name: "a.wgsl", text: "fn task() -> f32 { return helper(); }\n" },
            NamedText {
                name: "b.wgsl",
                text: "fn helper() -> f32 { return 2.0; }\nfn other() -> f32 { return 3.0; }\n",
            },
        ];
        let framework = [NamedText { name: "types.wgsl", text: "struct Camera { view: mat4x4<f32>, }\n" }];
        let out = splice_files(&reference, &student, &framework, "a.wgsl", &["task"]).unwrap();
        assert!(out[0].contains("return helper();") && !out[0].contains("fn helper"));
        assert!(out[1].contains("fn helper") && out[1].contains("return 1.0;"), "other() stays the reference's");

        let clashing = [NamedText {
            name: "a.wgsl",
            text: "struct Camera { x: f32, }\nfn task() -> f32 { let c = Camera(1.0); return c.x; }\n",
        }];
        let err = splice_files(&reference, &clashing, &framework, "a.wgsl", &["task"]).unwrap_err();
        assert_eq!(
            err,
            SpliceError::Clash { name: "Camera".into(), file: "a.wgsl".into(), framework: "types.wgsl".into() }
        );
        assert!(err.to_string().contains("give yours another name"));
    }

    #[test]
    fn directives_declare_nothing() {
        let found = items("enable f16;\nconst_assert K > 0.0;\nconst K = 1.0;\n");
        let kinds: Vec<_> = found.iter().map(|i| (i.kind, i.name.as_str())).collect();
        assert_eq!(kinds, [(ItemKind::Directive, ""), (ItemKind::Directive, ""), (ItemKind::Const, "K")]);
    }
}
