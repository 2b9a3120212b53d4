//! Renderers kept per scene on one device: what the grader, the workbench's worker and the
//! shader fuzzer all need, since making a renderer uploads its scene and each shader change
//! compiles pipelines.

use std::collections::HashMap;
use std::hash::Hash;
use std::path::PathBuf;

use crate::assets::Assets;
use crate::{Gpu, RenderError, Renderer, Scene};

/// Renderers on one device, one per key (a scene file, a scene's content and a role), each made
/// the first time its key is asked for and kept with the shaders last loaded into it.
/// [`Renderer::set_shaders`] compiles only when the text changed, so a caller hands every
/// renderer the set it should draw with and pays for compiling once.
///
/// The scenes' meshes and textures come from `A`: a folder on disk, or the files a page
/// downloaded ([`crate::assets::MemoryAssets`]).
///
/// A lost device takes every renderer with it: make a new `Renderers` on the new device.
pub struct Renderers<K, A = PathBuf> {
    gpu: Gpu,
    assets: A,
    by_key: HashMap<K, Renderer>,
}

impl<K: Eq + Hash, A: Assets> Renderers<K, A> {
    /// Renderers on `gpu` whose scenes name meshes and textures in `assets`.
    pub fn new(gpu: &Gpu, assets: A) -> Self {
        Self { gpu: gpu.clone(), assets, by_key: HashMap::new() }
    }

    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The renderer of `key`; on first use made for the scene `scene` gives (which is not
    /// called again for that key).
    pub fn get<E: From<RenderError>>(
        &mut self,
        key: K,
        scene: impl FnOnce() -> Result<Scene, E>,
    ) -> Result<&mut Renderer, E> {
        use std::collections::hash_map::Entry;
        match self.by_key.entry(key) {
            Entry::Occupied(e) => Ok(e.into_mut()),
            Entry::Vacant(slot) => Ok(slot.insert(Renderer::new(&self.gpu, scene()?, &self.assets)?)),
        }
    }

    /// Every renderer made so far, with its key.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (&K, &mut Renderer)> {
        self.by_key.iter_mut()
    }

    pub fn is_empty(&self) -> bool {
        self.by_key.is_empty()
    }
}
