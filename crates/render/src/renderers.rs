//! Renderers kept per scene on one device: what the grader, the workbench's worker and the
//! shader fuzzer all need, since making a renderer uploads its scene and each shader change
//! compiles pipelines.

use std::collections::HashMap;
use std::hash::Hash;
use std::path::PathBuf;

use crate::assets::Assets;
use crate::inspect::Comparison;
use crate::shader::{Diagnostic, ShaderSet};
use crate::texture::SharedTextures;
use crate::{ColourTarget, Gpu, PendingReading, RenderError, RenderRequest, Renderer, Scene};

/// Renderers on one device, one per key (a scene file, a scene's content and a role), each made
/// the first time its key is asked for and kept with the shaders last loaded into it.
/// [`Renderer::set_shaders`] compiles only when the text changed, so a caller hands every
/// renderer the set it should draw with and pays for compiling once. The renderers share their
/// textures ([`SharedTextures`]).
///
/// The scenes' meshes and textures come from `A`: a folder on disk, or the files a page
/// downloaded ([`crate::assets::MemoryAssets`]).
///
/// A lost device takes every renderer with it: make a new `Renderers` on the new device.
pub struct Renderers<K, A = PathBuf> {
    textures: SharedTextures,
    assets: A,
    /// How many renderers are kept at most: past that the least recently used is dropped.
    keep: usize,
    /// Each renderer with when it was last asked for.
    by_key: HashMap<K, (Renderer, u64)>,
    asked: u64,
}

impl<K: Eq + Hash, A: Assets> Renderers<K, A> {
    /// Renderers on `gpu` whose scenes name meshes and textures in `assets`, every one kept.
    pub fn new(gpu: &Gpu, assets: A) -> Self {
        Self { textures: SharedTextures::new(gpu), assets, keep: usize::MAX, by_key: HashMap::new(), asked: 0 }
    }

    /// Keeps at most `keep` renderers (at least one), dropping the least recently used: what
    /// bounds the memory of a grader that meets many scenes, each renderer holding its
    /// targets, shadow map and pipelines.
    pub fn keeping(mut self, keep: usize) -> Self {
        self.keep = keep.max(1);
        self
    }

    pub fn gpu(&self) -> &Gpu {
        self.textures.gpu()
    }

    /// How many renderers are kept now.
    pub fn len(&self) -> usize {
        self.by_key.len()
    }

    pub fn is_empty(&self) -> bool {
        self.by_key.is_empty()
    }

    /// The renderer of `key`; on first use (or after it was dropped) made for the scene `scene`
    /// gives, which is not called otherwise.
    pub fn get<E: From<RenderError>>(
        &mut self,
        key: K,
        scene: impl FnOnce() -> Result<Scene, E>,
    ) -> Result<&mut Renderer, E> {
        self.asked += 1;
        let now = self.asked;
        if self.by_key.contains_key(&key) {
            let (renderer, asked) = self.by_key.get_mut(&key).expect("checked above");
            *asked = now;
            return Ok(renderer);
        }
        // The oldest goes first, so that no more than `keep` are held at once.
        if self.by_key.len() >= self.keep
            && let Some(oldest) = self.by_key.values().map(|(_, asked)| *asked).min()
        {
            self.by_key.retain(|_, (_, asked)| *asked != oldest);
        }
        let renderer = Renderer::sharing(&self.textures, scene()?, &self.assets)?;
        Ok(&mut self.by_key.entry(key).or_insert((renderer, now)).0)
    }
}

/// The workbench's renderers: per scene, the student's and the reference's, on one device, as
/// a [`Pair`]. The reference's code never changes; the student's is compiled into every scene
/// of its lab at once, so a picture of another scene (a task's, a view's Check jumped to) is
/// of the same code. Their pictures are for showing; what is judged is drawn by the checker's
/// own renderers.
pub struct Pairs<K, A = PathBuf> {
    /// The device, and the textures both sides of every pair sample.
    textures: SharedTextures,
    assets: A,
    /// The reference's code of each lab the pairs draw.
    references: Vec<ShaderSet>,
    /// What every renderer draws into.
    colour: ColourTarget,
    /// Per lab, the student's code last compiled cleanly, which a pair made later draws with.
    student: Vec<ShaderSet>,
    by_key: HashMap<K, Pair>,
    /// The reference's last picture ([`Pairs::pictures`]) and what it was of: the reference
    /// never changes, so a save draws only the student's side again.
    pub(crate) last_reference: Option<(K, RenderRequest, image::RgbaImage)>,
}

/// One scene's renderers: the student's, then the reference's.
pub type Pair = [Renderer; 2];

impl<K: Eq + Hash, A: Assets> Pairs<K, A> {
    /// Pairs on `gpu` whose scenes name meshes and textures in `assets`, the reference's side
    /// drawing its lab's code of `references`, both into `colour` targets: the page shows its
    /// pictures from 8-bit ones ([`ColourTarget::Display`]); the native workbench reads float
    /// ones, whose NaN it shows in magenta.
    pub fn new(gpu: &Gpu, assets: A, references: Vec<ShaderSet>, colour: ColourTarget) -> Self {
        Self {
            textures: SharedTextures::new(gpu),
            assets,
            references,
            colour,
            student: Vec::new(),
            by_key: HashMap::new(),
            last_reference: None,
        }
    }

    pub fn gpu(&self) -> &Gpu {
        self.textures.gpu()
    }

    /// The pair of `key`; on first use made for the scene `scene` gives (which is not called
    /// again for that key), with the reference's code and the student's last good code.
    pub fn get(&mut self, key: K, scene: impl FnOnce() -> Result<Scene, String>) -> Result<&mut Pair, String> {
        use std::collections::hash_map::Entry;
        match self.by_key.entry(key) {
            Entry::Occupied(e) => Ok(e.into_mut()),
            Entry::Vacant(slot) => {
                let scene = scene()?;
                let make = |scene| {
                    Renderer::sharing_for(&self.textures, scene, &self.assets, self.colour).map_err(|e| e.to_string())
                };
                let (mut student, mut reference) = (make(scene.clone())?, make(scene)?);
                let lab = reference.lab().name();
                let code = self.references.iter().find(|set| set.lab == lab);
                let code = code.ok_or_else(|| format!("there is no reference for the {lab} lab"))?;
                reference.set_shaders(code).map_err(|d| format!("the reference: {}", Diagnostic::one_line(&d)))?;
                if let Some(good) = self.student.iter().find(|set| set.lab == lab) {
                    // It compiled for every other scene of the lab; should this scene not take
                    // it, the next compile says why.
                    let _ = student.set_shaders(good);
                }
                Ok(slot.insert([student, reference]))
            }
        }
    }

    /// Compiles the student's `code` into the student renderer of every pair of its lab, the
    /// pair of `first` made first when it is missing (so that there is always one to compile
    /// for). On success it is the code later pairs of the lab are made with; on failure the
    /// first failure's diagnostics are returned and every renderer keeps drawing its last good
    /// code. `Err` when the pair of `first` cannot be made.
    pub fn compile(
        &mut self,
        code: ShaderSet,
        first: K,
        scene: impl FnOnce() -> Result<Scene, String>,
    ) -> Result<Result<(), Vec<Diagnostic>>, String> {
        self.get(first, scene)?;
        let mut failed = None;
        for [student, _] in self.by_key.values_mut().filter(|[student, _]| student.lab().name() == code.lab) {
            if let Err(d) = student.set_shaders(&code) {
                failed.get_or_insert(d);
            }
        }
        Ok(match failed {
            Some(d) => Err(d),
            None => {
                self.student.retain(|set| set.lab != code.lab);
                self.student.push(code);
                Ok(())
            }
        })
    }
}

impl<K: Eq + Hash, A: Assets> Pairs<K, A> {
    /// Starts reading both sides' values at `pixel` of `request` in the pair of `key` (the
    /// pixel inspector), without waiting (the executor polls for them, or waits on a thread that may).
    pub fn inspect(
        &mut self,
        key: K,
        scene: impl FnOnce() -> Result<Scene, String>,
        request: &RenderRequest,
        pixel: [u32; 2],
    ) -> Result<PendingComparison, String> {
        let [student, reference] = self.get(key, scene)?;
        let student = student.inspect_later(request, pixel).map_err(|e| match e {
            RenderError::NoShaders => "your shaders have not compiled yet".to_owned(),
            e => e.to_string(),
        })?;
        let reference = reference.inspect_later(request, pixel).map_err(|e| e.to_string())?;
        Ok(PendingComparison([student, reference]))
    }
}

/// Both sides' readings of one pixel on their way: the student's, then the reference's.
pub struct PendingComparison([PendingReading; 2]);

impl PendingComparison {
    /// Whether both have arrived, without waiting.
    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        self.0.iter().all(|reading| reading.is_ready(gpu))
    }

    /// The comparison, once [`PendingComparison::is_ready`] said so.
    pub fn take(self) -> Result<Comparison, String> {
        compare(self.0.map(PendingReading::take))
    }
}

fn compare([student, reference]: [Result<crate::inspect::Reading, RenderError>; 2]) -> Result<Comparison, String> {
    match (student, reference) {
        (Ok(student), Ok(reference)) => Ok(Comparison::new(&student, &reference)),
        (Err(e), _) | (_, Err(e)) => Err(e.to_string()),
    }
}
