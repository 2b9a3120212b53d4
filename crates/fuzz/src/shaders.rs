//! Mutation fuzzing of the shader path a student's save takes: read → parse → validate →
//! interface check → pipeline → render. The handout's and the reference's lab files are
//! turned into what students type (deleted, swapped and stray tokens, random bytes, cut-off
//! files, absurd nesting, huge arrays, endless loops, recursion, wrong bindings and entry
//! points, non-UTF-8), and each case is classified by the step that stopped it.
//!
//! A case runs in-process ([`Harness::run`]); the `shadelab-fuzz` command runs cases in child
//! processes so that a case that never finishes, or takes the process down, is counted too.

use shadelab_render::shader::{Diagnostic, ShaderSet, SourceFile, Stage};
use shadelab_render::{Gpu, Lab, RenderRequest, Renderers, Scene, workspace_root};
use shadelab_rng::Rng;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What was done to the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Operator {
    DeleteToken,
    SwapTokens,
    DuplicateToken,
    ReplaceToken,
    RandomBytes,
    Truncate,
    DeepNesting,
    LongExpression,
    HugeArray,
    EndlessLoop,
    LongLoop,
    Recursion,
    WrongBinding,
    WrongEntryPoint,
    NotUtf8,
}

impl Operator {
    pub const ALL: &[Operator] = &[
        Operator::DeleteToken,
        Operator::SwapTokens,
        Operator::DuplicateToken,
        Operator::ReplaceToken,
        Operator::RandomBytes,
        Operator::Truncate,
        Operator::DeepNesting,
        Operator::LongExpression,
        Operator::HugeArray,
        Operator::EndlessLoop,
        Operator::LongLoop,
        Operator::Recursion,
        Operator::WrongBinding,
        Operator::WrongEntryPoint,
        Operator::NotUtf8,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Operator::DeleteToken => "delete-token",
            Operator::SwapTokens => "swap-tokens",
            Operator::DuplicateToken => "duplicate-token",
            Operator::ReplaceToken => "replace-token",
            Operator::RandomBytes => "random-bytes",
            Operator::Truncate => "truncate",
            Operator::DeepNesting => "deep-nesting",
            Operator::LongExpression => "long-expression",
            Operator::HugeArray => "huge-array",
            Operator::EndlessLoop => "endless-loop",
            Operator::LongLoop => "1e9-loop",
            Operator::Recursion => "recursion",
            Operator::WrongBinding => "wrong-binding",
            Operator::WrongEntryPoint => "wrong-entry-point",
            Operator::NotUtf8 => "not-utf8",
        }
    }
}

/// One fuzz input: a lab file replaced by mutated bytes.
#[derive(Clone, Debug)]
pub struct Case {
    pub index: u64,
    pub operator: Operator,
    pub lab: Lab,
    /// Which folder the file came from: `shaders` (the handout) or `solutions`.
    pub origin: &'static str,
    /// The file's name in the lab's folder.
    pub file: &'static str,
    pub bytes: Vec<u8>,
    /// Where the edit is (byte offset), for judging how close the diagnostic lands.
    pub offset: usize,
}

const ORIGINS: &[&str] = &["shaders", "solutions"];
/// Every file a student edits, in every lab.
fn lab_files() -> impl Iterator<Item = (Lab, &'static str)> {
    Lab::ALL.iter().flat_map(|&lab| lab.files().iter().map(move |&file| (lab, file)))
}

/// Every function: the offset just inside its body (after the `{`) and a statement that
/// returns a zero value of its return type (`return T();`, or `return;`).
fn function_bodies(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(at) = text[from..].find("\nfn ") {
        let start = from + at + 1;
        let Some(brace) = text[start..].find('{') else { break };
        let header = &text[start..start + brace];
        let early_return = match header.rsplit_once("->") {
            // Entry points' results carry attributes (`@location(0) vec4<f32>`).
            Some((_, ty)) => format!("return {}();", ty.trim().rsplit(' ').next().unwrap_or("f32")),
            None => "return;".to_owned(),
        };
        out.push((start + brace + 1, early_return));
        from = start + 1;
    }
    out
}

fn occurrences(text: &str, needle: &str) -> Vec<usize> {
    text.match_indices(needle).map(|(i, _)| i).collect()
}

fn splice(text: &str, range: std::ops::Range<usize>, with: &str) -> Vec<u8> {
    let mut out = Vec::with_capacity(text.len() + with.len());
    out.extend_from_slice(&text.as_bytes()[..range.start]);
    out.extend_from_slice(with.as_bytes());
    out.extend_from_slice(&text.as_bytes()[range.end..]);
    out
}

/// Applies `operator` to `text`: the new bytes and where the edit is.
fn mutate(rng: &mut Rng, operator: Operator, text: &str) -> (Vec<u8>, usize) {
    let toks = shadelab_render::shader::token_ranges(text);
    let token = |rng: &mut Rng| toks[rng.below(toks.len())].clone();
    let bodies = function_bodies(text);
    let body = |rng: &mut Rng| rng.pick(&bodies).0;
    match operator {
        Operator::DeleteToken => {
            let t = token(rng);
            (splice(text, t.clone(), ""), t.start)
        }
        Operator::SwapTokens => {
            let i = rng.below(toks.len() - 1);
            let (a, b) = (toks[i].clone(), toks[i + 1].clone());
            let swapped = format!("{}{}{}", &text[b.clone()], &text[a.end..b.start], &text[a.clone()]);
            (splice(text, a.start..b.end, &swapped), a.start)
        }
        Operator::DuplicateToken => {
            let t = token(rng);
            (splice(text, t.end..t.end, &format!(" {}", &text[t.clone()])), t.start)
        }
        Operator::ReplaceToken => {
            let (t, other) = (token(rng), token(rng));
            (splice(text, t.clone(), &text[other]), t.start)
        }
        Operator::RandomBytes => {
            let at = rng.below(text.len() + 1);
            let noise: Vec<u8> = (0..1 + rng.below(8)).map(|_| rng.next_u64() as u8).collect();
            let mut out = text.as_bytes()[..at].to_vec();
            out.extend_from_slice(&noise);
            out.extend_from_slice(&text.as_bytes()[at..]);
            (out, at)
        }
        Operator::Truncate => {
            let at = rng.below(text.len());
            (text.as_bytes()[..at].to_vec(), at)
        }
        Operator::DeepNesting => {
            let depth = *rng.pick(&[10, 100, 190, 250, 1_000, 20_000]);
            let at = body(rng);
            let line = format!("\n    let fuzz_deep = {}1.0{};", "(".repeat(depth), ")".repeat(depth));
            (splice(text, at..at, &line), at)
        }
        Operator::LongExpression => {
            let terms = *rng.pick(&[100, 10_000, 100_000]);
            let at = body(rng);
            let line = format!("\n    let fuzz_long = 1.0{};", " + 1.0".repeat(terms));
            (splice(text, at..at, &line), at)
        }
        Operator::HugeArray => {
            let len = *rng.pick(&["256", "1024", "1048576", "268435456", "4294967295"]);
            let at = body(rng);
            let line = format!(
                "\n    var fuzz_big: array<vec4<f32>, {len}>;\n    fuzz_big[u32(abs(fuzz_big[7].x)) % {len}u] = vec4<f32>(1.0);"
            );
            (splice(text, at..at, &line), at)
        }
        // The loops' results decide an early return on a value no compiler can rule out, so
        // none may drop them: a loop without effects goes, and so does a float loop under
        // lavapipe's fast math once its value overflows. llvmpipe also stops every loop after
        // 65 535 iterations, so both loops are nested: the "endless" one steps a full-period
        // 32-bit LCG back to its seed forever, the long one 1000 x 1000 x 1000 times.
        Operator::EndlessLoop => {
            let (at, early_return) = rng.pick(&bodies).clone();
            let code = format!(
                "\n    var fuzz_n = 1u;\n    var fuzz_steps = 0u;\n    loop {{ loop {{ fuzz_n = fuzz_n * 1664525u + 1013904223u; fuzz_steps += 1u; if fuzz_n == 1u {{ break; }} }} if fuzz_steps == 3u {{ break; }} }}\n    if fuzz_steps == 7u {{ {early_return} }}"
            );
            (splice(text, at..at, &code), at)
        }
        Operator::LongLoop => {
            let (at, early_return) = rng.pick(&bodies).clone();
            let code = format!(
                "\n    var fuzz_acc = 1u;\n    for (var i = 0u; i < 1000u; i++) {{ for (var j = 0u; j < 1000u; j++) {{ for (var k = 0u; k < 1000u; k++) {{ fuzz_acc = fuzz_acc * 1664525u + 1013904223u; }} }} }}\n    if fuzz_acc == 7u {{ {early_return} }}"
            );
            (splice(text, at..at, &code), at)
        }
        Operator::Recursion => {
            let at = body(rng);
            let call = "\n    _ = fuzz_recurse(1.0);";
            let mut out = splice(text, at..at, call);
            out.extend_from_slice(b"\nfn fuzz_recurse(x: f32) -> f32 {\n    return fuzz_recurse(x * 0.5);\n}\n");
            (out, at)
        }
        Operator::WrongBinding => {
            let sites: Vec<usize> =
                occurrences(text, "@binding(").into_iter().chain(occurrences(text, "@group(")).collect();
            if sites.is_empty() {
                return mutate(rng, Operator::ReplaceToken, text);
            }
            let at = *rng.pick(&sites);
            let open = at + text[at..].find('(').expect("the needle has one") + 1;
            let close = open + text[open..].find(')').unwrap_or(0);
            let n = rng.pick(&["0", "1", "2", "3", "7", "15", "99", "4294967295"]);
            (splice(text, open..close, n), at)
        }
        Operator::WrongEntryPoint => {
            let sites: Vec<usize> = ["@vertex", "@fragment", "fn vs_main", "fn fs_main"]
                .iter()
                .flat_map(|needle| occurrences(text, needle))
                .collect();
            if sites.is_empty() {
                // light.wgsl has no entry point: rename one of its functions instead.
                let fns = occurrences(text, "fn ");
                let at = *rng.pick(&fns) + 3;
                return (splice(text, at..at, "x"), at);
            }
            let at = *rng.pick(&sites);
            let end = at + text[at..].find(|c: char| c.is_whitespace()).unwrap_or(0);
            let replacement = rng.pick(&["", "@compute", "@vertex", "@fragment", "fn main"]);
            (splice(text, at..end, replacement), at)
        }
        Operator::NotUtf8 => {
            let at = rng.below(text.len());
            let mut out = text.as_bytes().to_vec();
            out.insert(at, *rng.pick(&[0xff, 0xc3, 0x80, 0xfe]));
            (out, at)
        }
    }
}

/// The files a case starts from, read once.
pub struct Corpus {
    /// (origin, lab, file name, text).
    files: Vec<(&'static str, Lab, &'static str, String)>,
}

impl Corpus {
    pub fn load(root: &Path) -> Result<Self, String> {
        let mut files = Vec::new();
        for origin in ORIGINS {
            for (lab, name) in lab_files() {
                let path = root.join(origin).join(lab.name()).join(name);
                let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
                files.push((*origin, lab, name, text));
            }
        }
        Ok(Self { files })
    }

    /// Case `index` of the run seeded `seed`: the same input every time.
    pub fn case(&self, seed: u64, index: u64) -> Case {
        let mut rng = Rng::new(seed ^ index.wrapping_mul(0xa076_1d64_78bd_642f));
        let operator = *rng.pick(Operator::ALL);
        let (origin, lab, file, text) = rng.pick(&self.files);
        let (bytes, offset) = mutate(&mut rng, operator, text);
        Case { index, operator, lab: *lab, origin, file, bytes, offset }
    }
}

/// How far a case got.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// Compiled and rendered.
    Accepted,
    /// Stopped with diagnostics at this step.
    Rejected(Stage),
    /// Compiled, but the render failed with an error (reported, not a crash).
    RenderError,
    /// Did not finish within the time limit (counted by the runner).
    TimeLimit,
    /// Panicked (caught).
    Panic,
    /// Took its process down (counted by the runner).
    Abort,
}

impl Outcome {
    pub fn name(self) -> String {
        match self {
            Outcome::Accepted => "accepted".into(),
            Outcome::Rejected(stage) => format!("rejected-{stage}"),
            Outcome::RenderError => "render-error".into(),
            Outcome::TimeLimit => "time-limit".into(),
            Outcome::Panic => "panic".into(),
            Outcome::Abort => "abort".into(),
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        let stages = [Stage::Load, Stage::Parse, Stage::Validate, Stage::Interface, Stage::Pipeline];
        [Outcome::Accepted, Outcome::RenderError, Outcome::TimeLimit, Outcome::Panic, Outcome::Abort]
            .into_iter()
            .chain(stages.into_iter().map(Outcome::Rejected))
            .find(|o| o.name() == name)
    }
}

/// The result of one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub outcome: Outcome,
    /// For a rejection: every diagnostic names a file of the lab and a line inside it.
    pub positioned: bool,
    /// For a rejection: the first diagnostic is in the mutated file within three lines of the
    /// edit.
    pub near_edit: bool,
}

/// Renderers for the fuzzed labs on one device, reused across cases as the workbench reuses
/// them across saves.
pub struct Harness {
    root: PathBuf,
    renderers: Renderers<Lab>,
}

impl Harness {
    /// Makes the renderer of every lab with files to fuzz, so that a broken scene shows here
    /// rather than as a case's outcome.
    pub fn new(gpu: &Gpu) -> Result<Self, String> {
        let root = workspace_root();
        let mut renderers = Renderers::new(gpu, root.join("assets"));
        for lab in Lab::ALL.iter().copied().filter(|lab| !lab.files().is_empty()) {
            renderers.get(lab, || lab_scene(&root, lab)).map_err(|e| e.to_string())?;
        }
        Ok(Self { root, renderers })
    }

    pub fn run(&mut self, case: &Case) -> CaseResult {
        let lab_root = self.root.join(case.origin);
        let path = lab_root.join(case.lab.name()).join(case.file);
        let lines = |bytes: &[u8]| bytes.iter().filter(|&&b| b == b'\n').count() + 1;
        let rejected = |diagnostics: &[Diagnostic], files: &[Arc<SourceFile>]| {
            // A line inside the file it names; the renderer's own files (relative paths) are
            // not at hand here, so a line there only has to exist.
            let inside = |d: &Diagnostic| {
                let count = if d.path == path {
                    Some(lines(&case.bytes))
                } else {
                    files.iter().find(|f| f.path == d.path).map(|f| lines(f.text.as_bytes()))
                };
                d.line >= 1 && d.column >= 1 && count.is_none_or(|n| d.line as usize <= n)
            };
            let positioned = !diagnostics.is_empty() && diagnostics.iter().all(inside);
            let edit_line = lines(&case.bytes[..case.offset.min(case.bytes.len())]) as u32;
            let near_edit = diagnostics.first().is_some_and(|d| d.path == path && d.line.abs_diff(edit_line) <= 3);
            let stage = diagnostics.first().map_or(Stage::Pipeline, |d| d.stage);
            CaseResult { outcome: Outcome::Rejected(stage), positioned, near_edit }
        };
        let mutated = match SourceFile::from_bytes(&path, case.bytes.clone()) {
            Ok(file) => file,
            Err(d) => return rejected(&[d], &[]),
        };
        let set = match case.lab.load(&lab_root) {
            Ok(set) => set,
            Err(d) => return rejected(&d, &[]),
        };
        let files: Vec<Arc<SourceFile>> =
            set.files().iter().map(|f| if f.path == path { Arc::clone(&mutated) } else { Arc::clone(f) }).collect();
        let set = ShaderSet::from_files(&lab_root, case.lab.name(), files.clone());
        let Ok(renderer) = self.renderers.get(case.lab, || lab_scene(&self.root, case.lab)) else {
            return CaseResult { outcome: Outcome::RenderError, positioned: true, near_edit: true };
        };
        if let Err(diagnostics) = renderer.set_shaders(&set) {
            return rejected(&diagnostics, &files);
        }
        let request = RenderRequest::new(renderer.scene(), 48, 36, 1.5);
        let outcome = match renderer.render(&request) {
            Ok(_) => Outcome::Accepted,
            Err(_) => Outcome::RenderError,
        };
        CaseResult { outcome, positioned: true, near_edit: true }
    }
}

/// The lab's own scene, which its cases render.
fn lab_scene(root: &Path, lab: Lab) -> Result<Scene, Box<dyn std::error::Error>> {
    Ok(Scene::load(&root.join("tasks/scenes").join(format!("{}.json", lab.spec().scene)))?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_are_reproducible_and_cover_every_operator() {
        let corpus = Corpus::load(&workspace_root()).unwrap();
        let a: Vec<_> = (0..300).map(|i| corpus.case(5, i)).collect();
        let b: Vec<_> = (0..300).map(|i| corpus.case(5, i)).collect();
        assert!(a.iter().zip(&b).all(|(x, y)| x.bytes == y.bytes && x.operator == y.operator));
        for op in Operator::ALL {
            assert!(a.iter().any(|c| c.operator == *op), "{} never drawn", op.name());
        }
        assert!(a.iter().all(|c| c.offset <= c.bytes.len()));
    }
}
