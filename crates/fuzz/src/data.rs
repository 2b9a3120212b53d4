//! Structure-aware fuzzing of the JSON an instructor writes: the scenes under `tasks/scenes/`
//! and the task manifests under `tasks/`. Each case takes one committed file, parses it, breaks
//! one thing the way an edit goes wrong (a value of the wrong type, a missing or an unknown
//! field, an extreme number, a huge array, a wrong lab, a cut-off or garbled text) and runs the
//! loader the grader and the workbench use on it: [`Scene::load`] and then the scene's
//! animation at a few times, or [`load_tasks`] over a copy of `tasks/` with the file replaced.
//!
//! A case must load or be refused with a message that names the file, and, where one field
//! was broken, that field; it must never panic.

use serde_json::Value;
use shadelab_grade::manifest::load_tasks;
use shadelab_render::Scene;
use shadelab_render::scene::FrameState;
use shadelab_rng::Rng;
use std::path::{Path, PathBuf};

/// What was done to the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Mutation {
    WrongType,
    MissingField,
    ExtraField,
    ExtremeNumber,
    HugeArray,
    EmptyValue,
    WrongLab,
    BrokenText,
}

impl Mutation {
    pub const ALL: &[Mutation] = &[
        Mutation::WrongType,
        Mutation::MissingField,
        Mutation::ExtraField,
        Mutation::ExtremeNumber,
        Mutation::HugeArray,
        Mutation::EmptyValue,
        Mutation::WrongLab,
        Mutation::BrokenText,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Mutation::WrongType => "wrong-type",
            Mutation::MissingField => "missing-field",
            Mutation::ExtraField => "extra-field",
            Mutation::ExtremeNumber => "extreme-number",
            Mutation::HugeArray => "huge-array",
            Mutation::EmptyValue => "empty-value",
            Mutation::WrongLab => "wrong-lab",
            Mutation::BrokenText => "broken-text",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Scene,
    Manifest,
}

/// One fuzz input.
#[derive(Clone, Debug)]
pub struct Case {
    pub index: u64,
    pub mutation: Mutation,
    pub kind: Kind,
    /// The file it replaces, relative to `tasks/`.
    pub file: PathBuf,
    /// The key of the field it broke, where it broke one.
    pub field: Option<String>,
    pub text: String,
}

/// How a case ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    Loaded,
    /// Refused, with the message naming the file and (where one was broken) the field.
    Refused,
    /// Refused with a message that does not say where: the file or the broken field is missing.
    Unplaced(String),
    Panicked(String),
}

/// The committed scenes and manifests, parsed once.
pub struct Corpus {
    files: Vec<(Kind, PathBuf, Value)>,
}

impl Corpus {
    pub fn load(tasks: &Path) -> Result<Self, String> {
        let mut files = Vec::new();
        for (kind, dir) in [(Kind::Manifest, tasks.to_path_buf()), (Kind::Scene, tasks.join("scenes"))] {
            let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let mut paths: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "json"))
                .collect();
            paths.sort();
            for path in paths {
                let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
                let value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
                let relative = path.strip_prefix(tasks).map_err(|e| e.to_string())?.to_path_buf();
                files.push((kind, relative, value));
            }
        }
        Ok(Self { files })
    }

    /// Case `index` of the run seeded `seed`: the same input every time.
    pub fn case(&self, seed: u64, index: u64) -> Case {
        let mut rng = Rng::new(seed ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let (kind, file, value) = rng.pick(&self.files).clone();
        let mutation = *rng.pick(Mutation::ALL);
        let mut value = value;
        let field = mutate(&mut rng, mutation, &mut value);
        let mut text = serde_json::to_string_pretty(&value).expect("a JSON value prints");
        if mutation == Mutation::BrokenText {
            text = break_text(&mut rng, &text);
        }
        Case { index, mutation, kind, file, field, text }
    }
}

/// Every (path, value) below `value`, objects' keys and arrays' items.
fn paths(value: &Value, at: &mut Vec<PathStep>, out: &mut Vec<Vec<PathStep>>) {
    out.push(at.clone());
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                at.push(PathStep::Key(k.clone()));
                paths(v, at, out);
                at.pop();
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                at.push(PathStep::Index(i));
                paths(v, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum PathStep {
    Key(String),
    Index(usize),
}

fn get_mut<'a>(value: &'a mut Value, path: &[PathStep]) -> &'a mut Value {
    path.iter().fold(value, |v, step| match step {
        PathStep::Key(k) => &mut v[k.as_str()],
        PathStep::Index(i) => &mut v[*i],
    })
}

/// The nearest key on `path`, from the end: what an error about it should name.
fn key_of(path: &[PathStep]) -> Option<String> {
    path.iter().rev().find_map(|s| match s {
        PathStep::Key(k) => Some(k.clone()),
        PathStep::Index(_) => None,
    })
}

/// Applies `mutation` to `value`; returns the key of the field it broke.
fn mutate(rng: &mut Rng, mutation: Mutation, value: &mut Value) -> Option<String> {
    let mut all = Vec::new();
    paths(value, &mut Vec::new(), &mut all);
    let leaves: Vec<&Vec<PathStep>> = all.iter().filter(|p| !p.is_empty()).collect();
    let numbers: Vec<&Vec<PathStep>> =
        leaves.iter().copied().filter(|p| get_mut(&mut value.clone(), p).is_number()).collect();
    let objects: Vec<&Vec<PathStep>> = all.iter().filter(|p| get_mut(&mut value.clone(), p).is_object()).collect();
    match mutation {
        Mutation::WrongType => {
            let path = *rng.pick(&leaves);
            let target = get_mut(value, path);
            *target = match target {
                Value::Number(_) => Value::String("1.0".into()),
                Value::String(_) => Value::from(7),
                Value::Bool(_) => Value::from("true"),
                Value::Array(_) => Value::Object(Default::default()),
                Value::Object(_) => Value::Array(Vec::new()),
                Value::Null => Value::from(0),
            };
            key_of(path)
        }
        Mutation::MissingField => {
            let path = *rng.pick(&leaves);
            match path.split_last() {
                Some((PathStep::Key(k), parent)) => {
                    if let Value::Object(map) = get_mut(value, parent) {
                        map.remove(k);
                    }
                    // Optional fields may go: then the file loads, which is fine.
                    Some(k.clone())
                }
                Some((PathStep::Index(i), parent)) => {
                    if let Value::Array(items) = get_mut(value, parent) {
                        items.remove(*i);
                    }
                    key_of(parent)
                }
                None => None,
            }
        }
        Mutation::ExtraField => {
            let path = *rng.pick(&objects);
            let key = format!("extra_{}", rng.below(100));
            if let Value::Object(map) = get_mut(value, path) {
                map.insert(key.clone(), Value::from(1));
            }
            Some(key)
        }
        Mutation::ExtremeNumber => {
            if numbers.is_empty() {
                return None;
            }
            let path = *rng.pick(&numbers);
            let extreme = *rng.pick(&[1e308, -1e308, 1e-308, 0.0, -0.0, 4_294_967_296.0, -1.0, 1e12]);
            *get_mut(value, path) = serde_json::Number::from_f64(extreme).map_or(Value::Null, Value::Number);
            key_of(path)
        }
        Mutation::HugeArray => {
            let arrays: Vec<&Vec<PathStep>> =
                all.iter().filter(|p| get_mut(&mut value.clone(), p).is_array()).collect();
            if arrays.is_empty() {
                return None;
            }
            let path = *rng.pick(&arrays);
            if let Value::Array(items) = get_mut(value, path)
                && let Some(first) = items.first().cloned()
            {
                let n = *rng.pick(&[1_000usize, 20_000, 100_000]);
                items.resize(n, first);
            }
            key_of(path)
        }
        Mutation::EmptyValue => {
            let path = *rng.pick(&leaves);
            let target = get_mut(value, path);
            *target = match target {
                Value::String(_) => Value::from(""),
                Value::Array(_) => Value::Array(Vec::new()),
                Value::Object(_) => Value::Object(Default::default()),
                _ => Value::Null,
            };
            key_of(path)
        }
        Mutation::WrongLab => {
            let lab = *rng.pick(&["", "Shadow", "shadows", "../shadow", "envmap ", "normal-map", "\u{1F600}"]);
            match value.get_mut("lab") {
                Some(v) => {
                    *v = Value::from(lab);
                    Some("lab".into())
                }
                None => match value.get_mut("scene") {
                    Some(v) => {
                        *v = Value::from(format!("scenes/{lab}.json"));
                        Some("scene".into())
                    }
                    None => None,
                },
            }
        }
        Mutation::BrokenText => None,
    }
}

/// The text cut off, garbled, or with a bare NaN or Infinity (which JSON has no words for).
fn break_text(rng: &mut Rng, text: &str) -> String {
    let cut = |rng: &mut Rng| {
        let mut at = rng.below(text.len());
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        at
    };
    match rng.below(4) {
        0 => text[..cut(rng)].to_owned(),
        1 => {
            let at = cut(rng);
            format!("{}{}{}", &text[..at], rng.pick(&["NaN", "Infinity", "-inf", "1e999"]), &text[at..])
        }
        2 => text.replacen(':', "", 1 + rng.below(3)),
        _ => {
            let at = cut(rng);
            format!("{}{}{}", &text[..at], rng.pick(&["}", "]", ",", "\"", "\u{feff}", "\0"]), &text[at..])
        }
    }
}

/// Runs cases against the loaders, in a scratch copy of `tasks/`.
pub struct Harness {
    tasks: PathBuf,
    scratch: PathBuf,
}

impl Harness {
    /// Copies `tasks` into `scratch` (which it empties first).
    pub fn new(tasks: &Path, scratch: &Path) -> Result<Self, String> {
        let _ = std::fs::remove_dir_all(scratch);
        shadelab_grade::copy_dir(tasks, &scratch.join("tasks")).map_err(|e| e.to_string())?;
        Ok(Self { tasks: tasks.to_path_buf(), scratch: scratch.to_path_buf() })
    }

    pub fn run(&self, case: &Case) -> Outcome {
        let tasks = self.scratch.join("tasks");
        let path = tasks.join(&case.file);
        if let Err(e) = std::fs::write(&path, &case.text) {
            return Outcome::Unplaced(format!("cannot write the case: {e}"));
        }
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match case.kind {
            Kind::Scene => Scene::load(&path)
                .map(|scene| {
                    // The scene's animation with these numbers: errors are fine, panics are not.
                    for t in [0.0, 1.7, 1e6] {
                        let _ = FrameState::at(&scene, t, 4.0 / 3.0);
                    }
                })
                .map_err(|e| e.to_string()),
            Kind::Manifest => load_tasks(&tasks)
                .map(|loaded| {
                    for t in &loaded {
                        let _ = t.judging();
                    }
                })
                .map_err(|e| e.to_string()),
        }));
        let original = self.tasks.join(&case.file);
        if let Err(e) = std::fs::copy(&original, &path) {
            return Outcome::Unplaced(format!("cannot restore {}: {e}", original.display()));
        }
        match result {
            Ok(Ok(())) => Outcome::Loaded,
            Ok(Err(message)) => {
                let names_file = case.file.file_name().is_some_and(|f| message.contains(&*f.to_string_lossy()));
                let names_field = case.field.as_ref().is_none_or(|f| message.contains(f.as_str()));
                if names_file && names_field { Outcome::Refused } else { Outcome::Unplaced(message) }
            }
            Err(panic) => Outcome::Panicked(
                panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                    .unwrap_or_default(),
            ),
        }
    }
}
