//! Where a scene's meshes and textures are read from: a folder (a checkout's or a bundle's
//! `assets/`) or files already in memory (the browser's copy of a bundle, fetched over HTTP,
//! where there is no file system to read).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A source of asset files, addressed by their path under `assets/` (`meshes/figure.obj`).
pub trait Assets {
    /// The bytes of the file at `path`.
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>>;

    /// `path` as an error message names it.
    fn show(&self, path: &Path) -> String;
}

/// A folder of assets on disk.
impl Assets for Path {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        std::fs::read(self.join(path))
    }

    fn show(&self, path: &Path) -> String {
        self.join(path).display().to_string()
    }
}

impl Assets for PathBuf {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.as_path().read(path)
    }

    fn show(&self, path: &Path) -> String {
        self.as_path().show(path)
    }
}

/// Files held in memory, by their path under a bundle's folder (`assets/` unless made with
/// [`MemoryAssets::under`]).
#[derive(Clone, Debug)]
pub struct MemoryAssets {
    folder: PathBuf,
    files: HashMap<PathBuf, Vec<u8>>,
}

impl Default for MemoryAssets {
    fn default() -> Self {
        Self::under("assets")
    }
}

impl MemoryAssets {
    /// Files of the bundle's folder `folder` (`tasks`, say), which errors name them under.
    pub fn under(folder: impl Into<PathBuf>) -> Self {
        Self { folder: folder.into(), files: HashMap::new() }
    }

    pub fn insert(&mut self, path: impl Into<PathBuf>, bytes: Vec<u8>) {
        self.files.insert(path.into(), bytes);
    }
}

impl Assets for MemoryAssets {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.files.get(path).cloned().ok_or_else(|| std::io::Error::from(std::io::ErrorKind::NotFound))
    }

    fn show(&self, path: &Path) -> String {
        self.folder.join(path).display().to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_and_folder_read_the_same_bytes_and_name_a_missing_file() {
        let folder = crate::workspace_root().join("assets");
        let path = Path::new("meshes/figure.obj");
        let mut memory = MemoryAssets::default();
        memory.insert(path, folder.read(path).unwrap());
        assert_eq!(memory.read(path).unwrap(), folder.read(path).unwrap());
        let missing = Path::new("meshes/missing.obj");
        assert_eq!(memory.read(missing).unwrap_err().kind(), std::io::ErrorKind::NotFound);
        assert_eq!(folder.read(missing).unwrap_err().kind(), std::io::ErrorKind::NotFound);
        assert_eq!(memory.show(missing), "assets/meshes/missing.obj");
    }
}
