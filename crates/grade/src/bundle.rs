//! The student bundle: what a course hands out. The handout `shaders/`, the tasks with their
//! public views and instructions, the scenes those views use, the assets, and the reference in
//! a [`reference::PACK`](crate::reference::PACK) for the workbench's reference view and Check;
//! no `solutions/`, no mutation files and no hidden view. The workbench and the grader run in
//! it as in a checkout (`shadelab --root BUNDLE`, `shadelab-grade --root BUNDLE shaders
//! --public`), and Check there gives the full grader's public verdicts.

use crate::manifest::{ManifestError, load_tasks};
use crate::{FileError, copy_dir};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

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
    let (files, bytes) = size(out)?;
    Ok(Written { files, bytes, tasks })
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
