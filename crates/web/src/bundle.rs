//! The student bundle as the page has it: every file of `shadelab-grade bundle`'s folder,
//! fetched over HTTP once at start (there is no file system to read in a browser), by the
//! list the site build writes beside them.

use shadelab_grade::manifest::{LoadedTask, ManifestError};
use shadelab_grade::reference::{Reference, ReferenceError};
use shadelab_render::assets::MemoryAssets;
use shadelab_render::scene::SceneError;
use shadelab_render::{Lab, Scene};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The list of the bundle's files, one relative path a line, that the site build writes.
pub const INDEX: &str = "files.txt";

/// A bundle's files by their path relative to its root.
#[derive(Clone, Debug, Default)]
pub struct Bundle {
    files: BTreeMap<PathBuf, Vec<u8>>,
}

#[derive(Debug, thiserror::Error)]
pub enum BundleError {
    #[error("the bundle has no {0}")]
    Missing(String),
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Manifest(#[from] ManifestError),
}

impl Bundle {
    pub fn insert(&mut self, path: impl Into<PathBuf>, bytes: Vec<u8>) {
        self.files.insert(path.into(), bytes);
    }

    /// Every file's path, sorted.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.keys().map(PathBuf::as_path)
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
        for path in self.paths() {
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
        let pack = shadelab_grade::reference::PACK;
        let bytes = self.files.get(Path::new(pack)).ok_or_else(|| BundleError::Missing(pack.to_owned()))?;
        Ok(Reference::from_pack(Path::new(""), bytes)?)
    }

    /// The lab's own scene, `tasks/scenes/<lab>.json`.
    pub fn scene(&self, lab: Lab) -> Result<Scene, BundleError> {
        let path = format!("tasks/scenes/{}.json", lab.name());
        Ok(Scene::from_json(path.clone(), &self.text(&path)?)?)
    }

    /// The handout's file `name` of `lab`, as the student starts from it.
    pub fn handout(&self, lab: Lab, name: &str) -> Result<String, BundleError> {
        self.text(&format!("shaders/{}/{name}", lab.name()))
    }

    /// The labs whose handout and scene the bundle holds, in [`Lab::ALL`]'s order.
    pub fn labs(&self) -> Vec<Lab> {
        Lab::ALL
            .iter()
            .copied()
            .filter(|lab| {
                self.files.contains_key(Path::new(&format!("tasks/scenes/{}.json", lab.name())))
                    && lab
                        .files()
                        .iter()
                        .all(|f| self.files.contains_key(&Path::new("shaders").join(lab.name()).join(f)))
            })
            .collect()
    }

    /// A bundle folder on disk (for tests and tools that run natively).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn read(root: &Path) -> std::io::Result<Self> {
        let mut bundle = Self::default();
        let index = std::fs::read_to_string(root.join(INDEX))?;
        for line in index.lines().filter(|l| !l.is_empty()) {
            bundle.insert(line, std::fs::read(root.join(line))?);
        }
        Ok(bundle)
    }

    /// The bundle served at `base` (a URL ending in `/`): its index, then every file it lists.
    #[cfg(target_arch = "wasm32")]
    pub async fn fetch(base: &str) -> Result<Self, String> {
        let index = fetch_bytes(&format!("{base}{INDEX}")).await?;
        let mut bundle = Self::default();
        for line in String::from_utf8_lossy(&index).lines().filter(|l| !l.is_empty()) {
            bundle.insert(line, fetch_bytes(&format!("{base}{line}")).await?);
        }
        Ok(bundle)
    }
}

/// The body of `url`, or why there is none.
#[cfg(target_arch = "wasm32")]
async fn fetch_bytes(url: &str) -> Result<Vec<u8>, String> {
    use wasm_bindgen::JsCast;
    use wasm_bindgen_futures::JsFuture;
    let window = web_sys::window().ok_or("no window")?;
    let fail = |e: wasm_bindgen::JsValue| format!("{url}: {e:?}");
    let response: web_sys::Response = JsFuture::from(window.fetch_with_str(url)).await.map_err(fail)?.unchecked_into();
    if !response.ok() {
        return Err(format!("{url}: HTTP {}", response.status()));
    }
    let buffer = JsFuture::from(response.array_buffer().map_err(fail)?).await.map_err(fail)?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}
