//! Generated variants of each task's reference code, the way mutation testing measures a test
//! suite: rewrites that keep the meaning (every one must pass the grader) and mutations that
//! change it (every one that changes the pictures must fail). Neither list is written by
//! hand, so the grader cannot be tuned to it.
//!
//! [`shadelab_wgsl`] parses and prints a task function, [`types`] infers enough types to keep the
//! variants compiling, [`ops`] holds the operators, [`generate`] applies them, and [`run`]
//! grades the variants and explains every mutation that survives.

pub mod edit;
pub mod ops;
pub mod run;
pub mod types;
use shadelab_wgsl as wgsl;

use ops::{Ctx, Edited, Facts, Kind, OPERATORS};
use shadelab_rng::Rng;
use std::fmt;

/// How a variant's file is saved: the encodings and layouts common editors write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    /// Windows line endings.
    Crlf,
    /// Indented with tabs, trailing spaces left in.
    Tabs,
    /// UTF-8 with a byte-order mark (Notepad's and VS Code's "UTF-8 with BOM").
    Bom,
    /// UTF-16 little-endian with a byte-order mark (Notepad's "Unicode").
    Utf16,
}

impl Encoding {
    pub const EDITORS: [Encoding; 4] = [Encoding::Crlf, Encoding::Tabs, Encoding::Bom, Encoding::Utf16];

    pub fn bytes(self, text: &str) -> Vec<u8> {
        match self {
            Encoding::Utf8 => text.as_bytes().to_vec(),
            Encoding::Crlf => text.replace('\n', "\r\n").into_bytes(),
            Encoding::Tabs => text.replace("    ", "\t").replace('\n', " \n").into_bytes(),
            Encoding::Bom => [&[0xef, 0xbb, 0xbf][..], text.as_bytes()].concat(),
            Encoding::Utf16 => [0xff, 0xfe].into_iter().chain(text.encode_utf16().flat_map(u16::to_le_bytes)).collect(),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Encoding::Utf8 => "utf-8",
            Encoding::Crlf => "crlf",
            Encoding::Tabs => "tabs",
            Encoding::Bom => "utf-8-bom",
            Encoding::Utf16 => "utf-16",
        }
    }
}

/// One generated variant of a task function.
#[derive(Clone, Debug)]
pub struct Variant {
    /// The operators and where they applied, e.g. `commute@2+rename-local@0`.
    pub name: String,
    pub kind: Kind,
    /// The task function as the variant writes it, then the items it declares.
    pub code: String,
    pub encoding: Encoding,
    /// The first line that differs from the reference's, before and after.
    pub change: String,
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} [{}]: {}", self.name, self.encoding.name(), self.change)
    }
}

/// What the generator needs to know about one task.
pub struct Source {
    /// The reference's definition of the task function.
    pub function: String,
    /// Every declaration the function can see (shared types, globals, other functions).
    pub declarations: wgsl::Declarations,
    pub facts: Facts,
}

/// Why a task function cannot be varied.
#[derive(Debug)]
pub struct GenerateError(pub String);

impl fmt::Display for GenerateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// At most this many places per operator and function: the look-at's 60 lines would give
/// hundreds of near-identical mutations of one kind otherwise.
const SITES_PER_OPERATOR: usize = 24;

/// Every place each operator of `kind` applies to `function`, as (operator index, site).
fn sites(source: &Source, function: &wgsl::Function, kind: Kind, tag: &str) -> Vec<(usize, usize, Edited)> {
    let env = types::Env::new(&source.declarations, function);
    let ctx = Ctx { env: &env, facts: &source.facts, tag };
    let mut out = Vec::new();
    for (k, op) in OPERATORS.iter().enumerate().filter(|(_, op)| op.kind == kind) {
        for n in 0..SITES_PER_OPERATOR {
            match (op.apply)(&ctx, function, n) {
                Some(edited) => out.push((k, n, edited)),
                None if n > 8 => break,
                None => {}
            }
        }
    }
    out
}

fn code(edited: &Edited) -> String {
    let mut text = wgsl::print_function(&edited.function);
    for item in &edited.items {
        text.push('\n');
        text.push_str(item);
        text.push('\n');
    }
    text
}

/// The first line where `code` differs from `reference`, as `before → after`.
fn change(reference: &str, code: &str) -> String {
    let (a, b): (Vec<&str>, Vec<&str>) = (reference.lines().collect(), code.lines().collect());
    let k = a.iter().zip(&b).position(|(x, y)| x != y).unwrap_or(a.len().min(b.len()));
    let line = |l: Option<&&str>| l.map_or("(nothing)".to_owned(), |s| s.trim().to_owned());
    format!("`{}` → `{}`", line(a.get(k)), line(b.get(k)))
}

/// Variants of the task function: every mutation (one operator at one place), and `rewrites`
/// rewrites — every single one, then seeded pairs of them, and the reference saved the ways
/// editors save it — in a seeded order.
pub fn generate(source: &Source, rewrites: usize, seed: u64) -> Result<(Vec<Variant>, Vec<Variant>), GenerateError> {
    let reference = wgsl::parse_function(&source.function)
        .map_err(|e| GenerateError(format!("cannot parse the reference's function: {e}")))?;
    let printed = wgsl::print_function(&reference);
    let mut rng = Rng::new(seed);
    let variant = |name: String, kind: Kind, edited: &Edited, encoding: Encoding| {
        let text = code(edited);
        Variant { name, kind, change: change(&printed, &text), code: text, encoding }
    };

    let mut mutations: Vec<Variant> = sites(source, &reference, Kind::Mutation, "m")
        .into_iter()
        .map(|(k, n, e)| variant(format!("{}@{n}", OPERATORS[k].name), Kind::Mutation, &e, Encoding::Utf8))
        .filter(|v| v.code != printed)
        .collect();
    dedup(&mut mutations);

    let singles = sites(source, &reference, Kind::Rewrite, "a");
    let mut out: Vec<Variant> = Encoding::EDITORS
        .iter()
        .map(|&enc| {
            let plain = Edited { function: reference.clone(), items: vec![] };
            Variant {
                name: format!("saved-as-{}", enc.name()),
                kind: Kind::Rewrite,
                change: format!("the file saved as {}", enc.name()),
                code: code(&plain),
                encoding: enc,
            }
        })
        .collect();
    out.extend(
        singles
            .iter()
            .map(|(k, n, e)| variant(format!("{}@{n}", OPERATORS[*k].name), Kind::Rewrite, e, Encoding::Utf8)),
    );
    // Pairs: a second rewrite on top of a first, until there are enough.
    let mut attempts = 0;
    while out.len() < rewrites && !singles.is_empty() && attempts < 20 * rewrites {
        attempts += 1;
        let (k, n, first) = &singles[rng.below(singles.len())];
        let seconds = sites(source, &first.function, Kind::Rewrite, "b");
        if seconds.is_empty() {
            continue;
        }
        let (k2, n2, second) = &seconds[rng.below(seconds.len())];
        let mut items = first.items.clone();
        items.extend(second.items.iter().cloned());
        let both = Edited { function: second.function.clone(), items };
        let encoding = [Encoding::Utf8, Encoding::Crlf, Encoding::Tabs][rng.below(3)];
        let name = format!("{}@{n}+{}@{n2}", OPERATORS[*k].name, OPERATORS[*k2].name);
        let v = variant(name, Kind::Rewrite, &both, encoding);
        if !out.iter().any(|o| o.code == v.code && o.encoding == v.encoding) {
            out.push(v);
        }
    }
    dedup(&mut out);
    rng.shuffle(&mut out);
    rng.shuffle(&mut mutations);
    Ok((out, mutations))
}

/// Drops variants whose code and encoding another one already has.
fn dedup(variants: &mut Vec<Variant>) {
    let mut seen: Vec<(String, Encoding)> = Vec::new();
    variants.retain(|v| {
        let key = (v.code.clone(), v.encoding);
        let fresh = !seen.contains(&key);
        seen.push(key);
        fresh
    });
}
