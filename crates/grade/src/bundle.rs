//! The student bundle: what a course hands out. The handout `shaders/`, the tasks with their
//! public views and instructions, the scenes those views use, the assets, and the reference in
//! a [`reference::PACK`](crate::reference::PACK) for the workbench's reference view and Check;
//! no `solutions/`, no mutation files and no hidden view. The workbench and the grader run in
//! it as in a checkout (`shadelab --root BUNDLE`, `shadelab-grade --root BUNDLE shaders
//! --public`), and Check there gives the full grader's public verdicts.
//!
//! The page reads a bundle without a file system: [`Bundle`] holds its files by path, fetched
//! by the list [`INDEX`] that [`write()`] puts beside them, and gives the tasks, the reference,
//! the assets and the handout from them.

use crate::manifest::{LoadedTask, ManifestError, load_tasks};
use crate::reference::{Reference, ReferenceError};
use crate::{FileError, copy_dir};
use serde_json::Value;
use shadelab_render::Lab;
use shadelab_render::assets::MemoryAssets;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The list of the files a reader of the bundle needs (the handout, the tasks with their
/// scenes and instructions, the assets and the pack), one path relative to the bundle a line.
pub const INDEX: &str = "files.txt";

/// The folders and files under a bundle's root that [`INDEX`] lists.
const LISTED: &[&str] = &["tasks", "shaders", "assets", crate::reference::PACK];

#[derive(Debug, thiserror::Error)]
pub enum BundleError {
    #[error(transparent)]
    Io(#[from] FileError),
    #[error("{}: {source}", path.display())]
    Json { path: PathBuf, source: serde_json::Error },
    #[error("{} is not empty and is not a bundle: choose another folder", .0.display())]
    NotABundle(PathBuf),
    /// The bundle was written but its tasks do not load: a scene a public view needs is missing.
    #[error("the bundle's tasks do not load: {0}")]
    Tasks(#[from] ManifestError),
    #[error("the bundle has no {0}")]
    Missing(String),
    #[error(transparent)]
    Reference(#[from] ReferenceError),
}

/// What a bundle holds, for the command's summary.
#[derive(Debug)]
pub struct Written {
    pub files: usize,
    pub bytes: u64,
    pub tasks: usize,
}

/// Writes the bundle of the checkout at `root` into `out`, replacing an earlier bundle there.
pub fn write(root: &Path, out: &Path) -> Result<Written, BundleError> {
    prepare(out)?;
    copy_dir(&root.join("shaders"), &out.join("shaders"))?;
    copy_dir(&root.join("assets"), &out.join("assets"))?;
    copy_dir(&root.join("tasks/instructions"), &out.join("tasks/instructions"))?;
    let tasks_dir = root.join("tasks");
    let mut scenes = BTreeSet::new();
    let mut tasks = 0;
    for entry in std::fs::read_dir(&tasks_dir).map_err(FileError::at(&tasks_dir))? {
        let path = entry.map_err(FileError::at(&tasks_dir))?.path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let text = std::fs::read_to_string(&path).map_err(FileError::at(&path))?;
        let json = |source| BundleError::Json { path: path.clone(), source };
        let mut manifest: Value = serde_json::from_str(&text).map_err(json)?;
        scenes.extend(manifest["scene"].as_str().map(str::to_owned));
        if let Some(views) = manifest.get_mut("views").and_then(Value::as_object_mut) {
            views.remove("hidden");
            let public = views.get("public").and_then(Value::as_array).into_iter().flatten();
            scenes.extend(public.filter_map(|v| v["scene"].as_str().map(str::to_owned)));
        }
        let target = out.join("tasks").join(path.file_name().expect("a file"));
        let text = serde_json::to_string_pretty(&manifest).map_err(json)? + "\n";
        std::fs::write(&target, text).map_err(FileError::at(&target))?;
        tasks += 1;
    }
    for scene in scenes {
        let (from, to) = (tasks_dir.join(&scene), out.join("tasks").join(&scene));
        if let Some(dir) = to.parent() {
            std::fs::create_dir_all(dir).map_err(FileError::at(dir))?;
        }
        std::fs::copy(&from, &to).map_err(FileError::at(&from))?;
    }
    let pack = crate::reference::pack(root)?;
    let pack_path = out.join(crate::reference::PACK);
    std::fs::write(&pack_path, pack).map_err(FileError::at(&pack_path))?;
    let readme = out.join("README.md");
    std::fs::write(&readme, STUDENT_README).map_err(FileError::at(&readme))?;
    write_framework(out)?;
    write_editor_setup(root, out)?;
    load_tasks(&out.join("tasks"))?;
    write_index(out)?;
    let (files, bytes) = size(out)?;
    Ok(Written { files, bytes, tasks })
}

/// Writes [`INDEX`]: every file under [`LISTED`], sorted, with `/` between names.
fn write_index(out: &Path) -> Result<(), FileError> {
    fn list(base: &Path, path: &Path, files: &mut Vec<String>) -> Result<(), FileError> {
        if path.is_dir() {
            for entry in std::fs::read_dir(path).map_err(FileError::at(path))? {
                list(base, &entry.map_err(FileError::at(path))?.path(), files)?;
            }
        } else if path.is_file() {
            let relative = path.strip_prefix(base).expect("under the bundle");
            files.push(relative.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/"));
        }
        Ok(())
    }
    let mut files = Vec::new();
    for top in LISTED {
        list(out, &out.join(top), &mut files)?;
    }
    files.sort();
    let index = out.join(INDEX);
    std::fs::write(&index, files.iter().map(|f| format!("{f}\n")).collect::<String>()).map_err(FileError::at(&index))
}

/// A bundle's files by their path relative to its root: the files [`INDEX`] lists.
#[derive(Clone, Debug, Default)]
pub struct Bundle {
    files: BTreeMap<PathBuf, Vec<u8>>,
}

impl Bundle {
    pub fn insert(&mut self, path: impl Into<PathBuf>, bytes: Vec<u8>) {
        self.files.insert(path.into(), bytes);
    }

    /// The bundle folder at `root`, read by its index.
    pub fn read(root: &Path) -> Result<Self, FileError> {
        let mut bundle = Self::default();
        let index = root.join(INDEX);
        for line in std::fs::read_to_string(&index).map_err(FileError::at(&index))?.lines().filter(|l| !l.is_empty()) {
            let path = root.join(line);
            bundle.insert(line, std::fs::read(&path).map_err(FileError::at(&path))?);
        }
        Ok(bundle)
    }

    /// The file at `path`, as text.
    pub fn text(&self, path: &str) -> Result<String, BundleError> {
        let bytes = self.files.get(Path::new(path)).ok_or_else(|| BundleError::Missing(path.to_owned()))?;
        Ok(String::from_utf8_lossy(bytes).into_owned())
    }

    /// The files under `assets/`, for the renderer.
    pub fn assets(&self) -> MemoryAssets {
        self.folder("assets")
    }

    /// The files under `folder`, by their path in it.
    fn folder(&self, folder: &str) -> MemoryAssets {
        let mut files = MemoryAssets::under(folder);
        for (path, bytes) in &self.files {
            if let Ok(relative) = path.strip_prefix(folder) {
                files.insert(relative, bytes.clone());
            }
        }
        files
    }

    /// Every task manifest (`tasks/*.json`) with its scenes, in id order, as the grader
    /// loads them.
    pub fn tasks(&self) -> Result<Vec<LoadedTask>, BundleError> {
        let folder = self.folder("tasks");
        let mut tasks = Vec::new();
        for path in self.files.keys() {
            if path.parent() == Some(Path::new("tasks")) && path.extension().is_some_and(|e| e == "json") {
                let name = path.strip_prefix("tasks").unwrap_or(path);
                tasks.push(LoadedTask::load(&folder, name)?);
            }
        }
        tasks.sort_by(|a, b| a.task.id.cmp(&b.task.id));
        Ok(tasks)
    }

    /// The reference, from the bundle's scrambled pack.
    pub fn reference(&self) -> Result<Reference, BundleError> {
        let pack = crate::reference::PACK;
        let bytes = self.files.get(Path::new(pack)).ok_or_else(|| BundleError::Missing(pack.to_owned()))?;
        Ok(Reference::from_pack(Path::new(""), bytes)?)
    }

    /// The handout's file `name` of `lab`, as the student starts from it.
    pub fn handout(&self, lab: Lab, name: &str) -> Result<String, BundleError> {
        self.text(&format!("shaders/{}/{name}", lab.name()))
    }

    /// The labs whose handout and scene the bundle holds, in [`Lab::ALL`]'s order.
    pub fn labs(&self) -> Vec<Lab> {
        let has = |path: PathBuf| self.files.contains_key(&path);
        Lab::ALL
            .iter()
            .copied()
            .filter(|lab| {
                has(PathBuf::from(format!("tasks/scenes/{}.json", lab.name())))
                    && lab.files().iter().all(|f| has(Path::new("shaders").join(lab.name()).join(f)))
            })
            .collect()
    }
}

/// The renderer's own WGSL that the lab files are composed with (the shared types, the debug
/// views' entry points), at the paths the handout's comments and the diagnostics name, so that
/// a student can read what `Camera` or `Light` holds.
fn write_framework(out: &Path) -> Result<(), FileError> {
    let mut written = BTreeSet::new();
    for lab in shadelab_render::Lab::ALL {
        // Labs share some (the types): each is written once.
        for file in lab.framework_files().into_iter().filter(|f| written.insert(f.path.clone())) {
            let path = out.join(&file.path);
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(FileError::at(dir))?;
            }
            std::fs::write(&path, &file.text).map_err(FileError::at(&path))?;
        }
    }
    Ok(())
}

/// The checkout's `.vscode/` with its tasks running the installed commands instead of
/// building them with cargo, which a bundle has nothing to build from.
fn write_editor_setup(root: &Path, out: &Path) -> Result<(), FileError> {
    let (from, to) = (root.join(".vscode"), out.join(".vscode"));
    if !from.is_dir() {
        return Ok(());
    }
    copy_dir(&from, &to)?;
    let tasks = to.join("tasks.json");
    if let Ok(text) = std::fs::read_to_string(&tasks) {
        let text = ["shadelab-render", "shadelab-grade", "shadelab"]
            .iter()
            .fold(text, |text, command| text.replace(&format!("cargo run --release -q -p {command} --"), command));
        std::fs::write(&tasks, text).map_err(FileError::at(&tasks))?;
    }
    Ok(())
}

/// An empty folder to write into: a new one, an empty one, or an earlier bundle (removed).
fn prepare(out: &Path) -> Result<(), BundleError> {
    if out.exists() {
        let empty = std::fs::read_dir(out).map_err(FileError::at(out))?.next().is_none();
        if !empty {
            if !out.join(crate::reference::PACK).is_file() {
                return Err(BundleError::NotABundle(out.to_owned()));
            }
            std::fs::remove_dir_all(out).map_err(FileError::at(out))?;
        }
    }
    let tasks = out.join("tasks");
    std::fs::create_dir_all(&tasks).map_err(FileError::at(&tasks))?;
    Ok(())
}

/// Files and bytes under `dir`.
fn size(dir: &Path) -> Result<(usize, u64), FileError> {
    let mut total = (0, 0);
    for entry in std::fs::read_dir(dir).map_err(FileError::at(dir))? {
        let entry = entry.map_err(FileError::at(dir))?;
        let meta = entry.metadata().map_err(FileError::at(&entry.path()))?;
        if meta.is_dir() {
            let (files, bytes) = size(&entry.path())?;
            total = (total.0 + files, total.1 + bytes);
        } else {
            total = (total.0 + 1, total.1 + meta.len());
        }
    }
    Ok(total)
}

const STUDENT_README: &str = "\
# Advanced texture mapping: your lab folder

Edit the WGSL under `shaders/`; the tasks and their instructions are in the workbench.

This folder holds no programs. Where your course hosts the workbench as a web page, use that:
nothing to install. To work natively, install the programs from the course's shadelab
checkout (`cargo install --locked --path crates/gui`, likewise `crates/render` and
`crates/grade`; its `./dev` installs the system packages they need), then, in this folder:

    shadelab --root .          # the workbench: your shaders live, the reference beside them
    shadelab-grade --root . shaders --public   # Check from the command line
    shadelab-render --check --shaders shaders  # compile only: errors as file:line:col

In VS Code, open this folder: the build task (Ctrl+Shift+B) runs the check and marks the
errors in your files; the recommended WGSL extension highlights them. In vim, `:set
makeprg=shadelab-render\\ --check\\ --shaders\\ shaders` and `:make` fill the quickfix list.
The types your files use (Camera, Light, ...) are in crates/render/src/passes/types.wgsl.

Every save re-renders; an error is shown at its line in your file while the last good shader
keeps rendering. Check grades the selected task on its public views, as the course's grader
does (the course also grades views you do not see here). Hand in the `shaders/` folder.
";
