//! Where the reference and the known mistakes come from: `solutions/` and `tasks/mutations/`
//! in a checkout, or the `reference.pack` of a student bundle (see [`crate::bundle`]), which
//! holds the same files so that the workbench shows the reference and Check grades as the
//! full grader does, without a readable answer key beside the handout.
//!
//! The pack is scrambled, not encrypted: its bytes are XORed with a fixed key stream, so no
//! text search, archive tool or editor shows a line of it, but anyone who reads this file can
//! unscramble it. The README says so; what keeps a course's grading honest is the hidden views,
//! which never leave the instructor's checkout.

use crate::FileError;
use crate::mutation::{self, Mutation, MutationError};
use shadelab_render::Lab;
use shadelab_render::shader::{Diagnostic, ShaderSet, Stage};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The pack's file name in a bundle's root.
pub const PACK: &str = "reference.pack";
const MAGIC: &[u8] = b"shadelab reference pack 1\n";
/// The key stream's seed: fixed, since the pack only has to be unreadable, not secret.
const SCRAMBLE_SEED: u64 = 0x5ade_1ab5_eed0_f00d;

/// The reference of one checkout or bundle.
pub struct Reference {
    root: PathBuf,
    /// `None` for a checkout (read from its folders); the pack's files by relative path.
    pack: Option<BTreeMap<PathBuf, Vec<u8>>>,
}

#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    #[error("{} has neither solutions/ nor {PACK}: it is not a checkout or a student bundle", .0.display())]
    Missing(PathBuf),
    #[error(transparent)]
    Unreadable(#[from] FileError),
    #[error("{}: not a reference pack, or a damaged one", .0.display())]
    Damaged(PathBuf),
}

impl Reference {
    /// The checkout's folders when `root/solutions` exists, else the bundle's pack.
    pub fn open(root: &Path) -> Result<Self, ReferenceError> {
        if root.join("solutions").is_dir() {
            return Ok(Self { root: root.to_owned(), pack: None });
        }
        let path = root.join(PACK);
        if !path.is_file() {
            return Err(ReferenceError::Missing(root.to_owned()));
        }
        let bytes = std::fs::read(&path).map_err(FileError::at(&path))?;
        Self::from_pack(root, &bytes)
    }

    /// The reference in a bundle's pack, read already (the browser fetches it); its files are
    /// named as if under `root`.
    pub fn from_pack(root: &Path, bytes: &[u8]) -> Result<Self, ReferenceError> {
        let files = unpack(bytes).ok_or_else(|| ReferenceError::Damaged(root.join(PACK)))?;
        Ok(Self { root: root.to_owned(), pack: Some(files) })
    }

    /// The reference's files of `lab`.
    pub fn lab(&self, lab: Lab) -> Result<ShaderSet, Vec<Diagnostic>> {
        let solutions = self.root.join("solutions");
        let Some(pack) = &self.pack else { return lab.load(&solutions) };
        let mut missing = Vec::new();
        let mut files = Vec::new();
        for name in lab.files() {
            let relative = Path::new("solutions").join(lab.name()).join(name);
            let path = self.root.join(&relative);
            match pack.get(&relative) {
                Some(bytes) => files.push((path, bytes.clone())),
                None => missing.push(Diagnostic::whole_file(&path, Stage::Load, format!("{PACK} has no {name}"))),
            }
        }
        let set = ShaderSet::from_bytes(&solutions, lab.name(), files);
        match (set, missing.is_empty()) {
            (Ok(set), true) => Ok(set),
            (Ok(_), false) => Err(missing),
            (Err(mut errors), _) => {
                errors.extend(missing);
                Err(errors)
            }
        }
    }

    /// The known mistakes and valid alternatives of `task`, sorted by name.
    pub fn mutations(&self, task: &str) -> Result<Vec<Mutation>, MutationError> {
        let Some(pack) = &self.pack else { return mutation::load(&self.root.join("tasks"), task) };
        let folder = Path::new("tasks/mutations").join(task);
        let mut found = Vec::new();
        for (relative, bytes) in pack.range(folder.clone()..) {
            if !relative.starts_with(&folder) {
                break;
            }
            let text = String::from_utf8_lossy(bytes);
            found.push(mutation::parse(task, &self.root.join(relative), &text)?);
        }
        found.sort_by(|a, b| a.name.cmp(&b.name));
        Ok(found)
    }
}

/// The pack of a checkout: every reference file of every lab and every mutation file.
pub fn pack(root: &Path) -> Result<Vec<u8>, FileError> {
    let mut files: BTreeMap<PathBuf, Vec<u8>> = BTreeMap::new();
    for lab in Lab::ALL {
        for name in lab.files() {
            let relative = Path::new("solutions").join(lab.name()).join(name);
            let path = root.join(&relative);
            files.insert(relative, std::fs::read(&path).map_err(FileError::at(&path))?);
        }
    }
    let mutations = root.join("tasks/mutations");
    for task in std::fs::read_dir(&mutations).map_err(FileError::at(&mutations))? {
        let task = task.map_err(FileError::at(&mutations))?.path();
        let Ok(entries) = std::fs::read_dir(&task) else { continue };
        for entry in entries {
            let path = entry.map_err(FileError::at(&task))?.path();
            if path.extension().is_some_and(|e| e == "wgsl") {
                let relative = path.strip_prefix(root).expect("under the root").to_path_buf();
                files.insert(relative, std::fs::read(&path).map_err(FileError::at(&path))?);
            }
        }
    }
    let mut body = Vec::new();
    for (path, bytes) in &files {
        let name = path.to_string_lossy().replace('\\', "/");
        for part in [name.as_bytes(), bytes] {
            body.extend_from_slice(&(part.len() as u32).to_le_bytes());
            body.extend_from_slice(part);
        }
    }
    scramble(&mut body);
    Ok([MAGIC, &body].concat())
}

fn unpack(bytes: &[u8]) -> Option<BTreeMap<PathBuf, Vec<u8>>> {
    let mut body = bytes.strip_prefix(MAGIC)?.to_vec();
    scramble(&mut body);
    let mut files = BTreeMap::new();
    let mut rest = body.as_slice();
    let take = |rest: &mut &[u8]| -> Option<Vec<u8>> {
        let (len, after) = rest.split_first_chunk::<4>()?;
        let len = u32::from_le_bytes(*len) as usize;
        let (part, after) = (after.get(..len)?, after.get(len..)?);
        *rest = after;
        Some(part.to_vec())
    };
    while !rest.is_empty() {
        let name = String::from_utf8(take(&mut rest)?).ok()?;
        let data = take(&mut rest)?;
        // Only the two folders the pack is made of, and nothing that climbs out of them.
        let path = PathBuf::from(&name);
        let plain = path.components().all(|c| matches!(c, std::path::Component::Normal(_)));
        if !plain || !(path.starts_with("solutions") || path.starts_with("tasks/mutations")) {
            return None;
        }
        files.insert(path, data);
    }
    Some(files)
}

/// XOR with the fixed key stream: its own inverse.
fn scramble(bytes: &mut [u8]) {
    let mut rng = shadelab_rng::Rng::new(SCRAMBLE_SEED);
    for chunk in bytes.chunks_mut(8) {
        let key = rng.next_u64().to_le_bytes();
        chunk.iter_mut().zip(key).for_each(|(b, k)| *b ^= k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pack_holds_the_checkout_unreadably_and_refuses_damage() {
        let root = shadelab_render::workspace_root();
        let bytes = pack(&root).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        assert!(!text.contains("fn ") && !text.contains("solutions/"), "nothing of it reads as text");
        let files = unpack(&bytes).unwrap();
        let shadow = std::fs::read(root.join("solutions/shadow/shadow.wgsl")).unwrap();
        assert_eq!(files[Path::new("solutions/shadow/shadow.wgsl")], shadow);
        assert!(files.keys().any(|p| p.starts_with("tasks/mutations/shadow-2.4")));
        assert!(unpack(&bytes[..bytes.len() - 3]).is_none(), "a cut-off pack");
        assert!(unpack(b"not a pack").is_none());
    }
}
