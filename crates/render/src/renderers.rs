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
/// a [`Pair`]. The reference's code never changes. The student's is compiled into the scene
/// it is edited in; a pair of another scene of its lab is brought to that code when it is next
/// asked for, so that its picture (a task's, a view's Check jumped to) is of the same code while
/// an edit costs one scene's compile, however many scenes the student has opened. Their
/// pictures are for showing; what is judged is drawn by the checker's own renderers.
pub struct Pairs<K, A = PathBuf> {
    maker: Maker<A>,
    /// Per lab, the student's code last compiled cleanly, which every pair of the lab draws
    /// once it is asked for.
    student: Vec<Compiled>,
    /// How many compiles succeeded: what tells a pair whose student side is behind.
    compiled: u64,
    /// Each pair with the compile its student side was last brought to (0: none).
    by_key: HashMap<K, (Pair, u64)>,
    /// The reference's last picture ([`Pairs::pictures`]) and what it was of: the reference
    /// never changes, so a save draws only the student's side again.
    pub(crate) last_reference: Option<(K, RenderRequest, image::RgbaImage)>,
}

/// One scene's renderers: the student's, then the reference's.
pub type Pair = [Renderer; 2];

/// A lab's student code that compiled, numbered by [`Pairs::compiled`].
struct Compiled {
    code: ShaderSet,
    number: u64,
}

/// What every pair is made with.
struct Maker<A> {
    /// The device, and the textures both sides of every pair sample.
    textures: SharedTextures,
    assets: A,
    /// The reference's code of each lab the pairs draw.
    references: Vec<ShaderSet>,
    /// What every renderer draws into.
    colour: ColourTarget,
}

impl<A: Assets> Maker<A> {
    /// The pair in `by_key` of `key` as it is, made for the scene `scene` gives when missing,
    /// with the compile its student side is at.
    fn kept<'a, K: Eq + Hash>(
        &self,
        by_key: &'a mut HashMap<K, (Pair, u64)>,
        key: K,
        scene: impl FnOnce() -> Result<Scene, String>,
    ) -> Result<&'a mut (Pair, u64), String> {
        use std::collections::hash_map::Entry;
        Ok(match by_key.entry(key) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(slot) => {
                let scene = scene()?;
                let make = |scene| {
                    Renderer::sharing_for(&self.textures, scene, &self.assets, self.colour).map_err(|e| e.to_string())
                };
                let (student, mut reference) = (make(scene.clone())?, make(scene)?);
                let lab = reference.lab().name();
                let code = self.references.iter().find(|set| set.lab == lab);
                let code = code.ok_or_else(|| format!("there is no reference for the {lab} lab"))?;
                reference.set_shaders(code).map_err(|d| format!("the reference: {}", Diagnostic::one_line(&d)))?;
                slot.insert(([student, reference], 0))
            }
        })
    }
}

impl<K: Eq + Hash, A: Assets> Pairs<K, A> {
    /// Pairs on `gpu` whose scenes name meshes and textures in `assets`, the reference's side
    /// drawing its lab's code of `references`, both into `colour` targets: the page shows its
    /// pictures from 8-bit ones ([`ColourTarget::Display`]); the native workbench reads float
    /// ones, whose NaN it shows in magenta.
    pub fn new(gpu: &Gpu, assets: A, references: Vec<ShaderSet>, colour: ColourTarget) -> Self {
        Self {
            maker: Maker { textures: SharedTextures::new(gpu), assets, references, colour },
            student: Vec::new(),
            compiled: 0,
            by_key: HashMap::new(),
            last_reference: None,
        }
    }

    pub fn gpu(&self) -> &Gpu {
        self.maker.textures.gpu()
    }

    /// The pair of `key`, its student side brought to the lab's last good code; on first use
    /// made for the scene `scene` gives (which is not called again for that key), with the
    /// reference's code. Should that code not take in this scene, the student's side draws
    /// nothing ([`crate::RenderError::NoShaders`]) rather than older code.
    pub fn get(&mut self, key: K, scene: impl FnOnce() -> Result<Scene, String>) -> Result<&mut Pair, String> {
        let (pair, at) = self.maker.kept(&mut self.by_key, key, scene)?;
        let [student, _] = pair;
        let lab = student.lab().name();
        if let Some(good) = self.student.iter().find(|good| good.code.lab == lab)
            && *at != good.number
        {
            if student.set_shaders(&good.code).is_err() {
                student.drop_shaders();
            }
            *at = good.number;
        }
        Ok(pair)
    }

    /// Compiles the student's `code` into the student renderer of the pair of `first`, made
    /// first when it is missing. On success it is the code every pair of the lab draws once
    /// it is next asked for ([`Pairs::get`]); on failure its diagnostics are returned and
    /// nothing changes: the lab's last good code stays the one its pairs are brought to.
    /// `Err` when the pair of `first` cannot be made.
    pub fn compile(
        &mut self,
        code: ShaderSet,
        first: K,
        scene: impl FnOnce() -> Result<Scene, String>,
    ) -> Result<Result<(), Vec<Diagnostic>>, String> {
        let number = self.compiled + 1;
        let ([student, _], at) = self.maker.kept(&mut self.by_key, first, scene)?;
        if let Err(d) = student.set_shaders(&code) {
            return Ok(Err(d));
        }
        *at = number;
        self.compiled = number;
        self.student.retain(|good| good.code.lab != code.lab);
        self.student.push(Compiled { code, number });
        Ok(Ok(()))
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
