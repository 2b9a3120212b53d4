//! Keys of renders by the content of everything that determines them, renders kept on disk
//! under those keys, and the student's most recent renders kept in memory.
//!
//! A key hashes (with xxh3-128, stable across toolchains and machines) the renderer's
//! fingerprint, the adapter, all shader text the modules are composed of, the scene's
//! description, the bytes of every asset it reads and the request. Change any of them — a
//! scene's bias, a mesh, the framework's WGSL, the renderer — and the key changes, so a cache
//! never serves a render of something else.

use shadelab_render::FloatImage;
use std::collections::{HashMap, VecDeque};
use std::fmt;
use std::path::{Path, PathBuf};

/// A 128-bit content hash.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ContentKey(u128);

impl fmt::Display for ContentKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:032x}", self.0)
    }
}

/// Feeds fields into a content key, each with its length, so that ("ab", "c") and ("a", "bc")
/// differ.
pub struct KeyHasher(xxhash_rust::xxh3::Xxh3);

impl KeyHasher {
    /// `domain` keeps keys of different kinds of things apart.
    pub fn new(domain: &str) -> Self {
        let mut h = Self(xxhash_rust::xxh3::Xxh3::new());
        h.str(domain);
        h
    }

    pub fn bytes(&mut self, bytes: &[u8]) {
        self.0.update(&(bytes.len() as u64).to_le_bytes());
        self.0.update(bytes);
    }

    pub fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }

    pub fn key(&mut self, key: ContentKey) {
        self.0.update(&key.0.to_le_bytes());
    }

    pub fn finish(self) -> ContentKey {
        ContentKey(self.0.digest128())
    }
}

/// The key of a file's bytes; a file that cannot be read gets the key of its error, so that
/// it differs from every readable file (the render then fails and is not cached anyway).
pub fn file_key(path: &Path) -> ContentKey {
    let mut h = KeyHasher::new("file");
    match std::fs::read(path) {
        Ok(bytes) => h.bytes(&bytes),
        Err(e) => h.str(&format!("unreadable: {e}")),
    }
    h.finish()
}

/// Keeps a render as a 16-bit PNG of its half-float bits (lossless: the targets are
/// Rgba16Float) with its time in `<file>.ms`.
pub fn store(file: &Path, image: &FloatImage, millis: f64) -> Result<(), StoreError> {
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let bits: Vec<u16> = image.pixels.iter().flat_map(|p| p.map(|c| half::f16::from_f32(c).to_bits())).collect();
    let png = image::ImageBuffer::<image::Rgba<u16>, Vec<u16>>::from_raw(image.width, image.height, bits)
        .ok_or(StoreError::Size { width: image.width, height: image.height, pixels: image.pixels.len() })?;
    // Written under another name and renamed, so that a process of the batch that reads the
    // cache at the same moment never sees half a file.
    let partial = file.with_extension(format!("{}.partial", std::process::id()));
    png.save_with_format(&partial, image::ImageFormat::Png)?;
    std::fs::rename(&partial, file)?;
    Ok(std::fs::write(file.with_extension("ms"), millis.to_string())?)
}

/// Why a render could not be kept (which only costs time: it is rendered again next time).
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error(transparent)]
    Io(#[from] std::io::Error),
    #[error(transparent)]
    Png(#[from] image::ImageError),
    #[error("a {width}x{height} image with {pixels} pixels")]
    Size { width: u32, height: u32, pixels: usize },
}

/// A render and how long it took, in milliseconds.
#[derive(Clone, Debug)]
pub struct Rendered {
    pub image: FloatImage,
    pub millis: f64,
}

/// What was most recently asked for by content key: the student's renders (the workbench
/// grades the lab after every save and a save changes one task's functions, so the other
/// tasks' renders are asked for again, unchanged; in a class, students who wrote the same
/// function share its renders) and comparisons. Only renders that succeeded are kept (a
/// failure may be the device's), and only a few, since a session never stops asking: the
/// least recently used goes first.
pub struct Recent<V> {
    capacity: usize,
    kept: HashMap<ContentKey, V>,
    /// Least recently used first.
    order: VecDeque<ContentKey>,
}

impl<V: Clone> Recent<V> {
    pub fn new(capacity: usize) -> Self {
        Self { capacity, kept: HashMap::new(), order: VecDeque::new() }
    }

    pub fn get(&mut self, key: ContentKey) -> Option<V> {
        let hit = self.kept.get(&key)?.clone();
        self.touch(key);
        Some(hit)
    }

    pub fn insert(&mut self, key: ContentKey, value: V) {
        if self.kept.insert(key, value).is_some() {
            self.touch(key);
            return;
        }
        self.order.push_back(key);
        while self.order.len() > self.capacity {
            if let Some(oldest) = self.order.pop_front() {
                self.kept.remove(&oldest);
            }
        }
    }

    pub fn len(&self) -> usize {
        self.kept.len()
    }

    pub fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }

    /// Keeps only what `keep` holds to.
    pub fn retain(&mut self, mut keep: impl FnMut(&V) -> bool) {
        self.kept.retain(|_, v| keep(v));
        let kept = &self.kept;
        self.order.retain(|k| kept.contains_key(k));
    }

    fn touch(&mut self, key: ContentKey) {
        if let Some(i) = self.order.iter().position(|k| *k == key) {
            self.order.remove(i);
        }
        self.order.push_back(key);
    }
}

/// A render or the diagnostics of why it failed (a failure is kept too: it would fail again).
pub type RenderResult = Result<Rendered, Vec<String>>;

/// The renders every submission of a class needs (the reference's, the known mistakes'), by
/// content key: the most recent in memory and, with a folder, all on disk, where the
/// processes of a batch and later runs find them. Failures stay in memory only.
pub struct RenderCache {
    memory: Recent<RenderResult>,
    dir: Option<PathBuf>,
}

impl RenderCache {
    /// Keeps the `kept` renders most recently asked for in memory, and every one in `dir`.
    pub fn new(kept: usize, dir: Option<PathBuf>) -> Self {
        Self { memory: Recent::new(kept), dir }
    }

    fn file(&self, key: ContentKey) -> Option<PathBuf> {
        self.dir.as_ref().map(|dir| dir.join(format!("{key}.png")))
    }

    /// What is kept under `key`, from memory or else from disk.
    pub fn get(&mut self, key: ContentKey) -> Option<RenderResult> {
        if let Some(hit) = self.memory.get(key) {
            return Some(hit);
        }
        let (image, millis) = load(&self.file(key)?)?;
        let rendered = Rendered { image, millis };
        self.memory.insert(key, Ok(rendered.clone()));
        Some(Ok(rendered))
    }

    pub fn insert(&mut self, key: ContentKey, result: RenderResult) {
        if let (Some(file), Ok(rendered)) = (self.file(key), &result) {
            // A cache that cannot be written only costs time.
            if let Err(e) = store(&file, &rendered.image, rendered.millis) {
                log::warn!("cannot keep a render in {}: {e}", file.display());
            }
        }
        self.memory.insert(key, result);
    }

    /// Forgets the failures: after a device was lost they may have been its fault.
    pub fn forget_failures(&mut self) {
        self.memory.retain(Result::is_ok);
    }
}

/// A render [`store`] kept, if it is there and whole.
pub fn load(file: &Path) -> Option<(FloatImage, f64)> {
    let millis = std::fs::read_to_string(file.with_extension("ms")).ok()?.trim().parse().ok()?;
    let png = image::open(file).ok()?.into_rgba16();
    let pixels = png.pixels().map(|p| p.0.map(|b| half::f16::from_bits(b).to_f32())).collect();
    Some((FloatImage { width: png.width(), height: png.height(), pixels }, millis))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rendered(value: f32) -> Rendered {
        Rendered { image: FloatImage { width: 1, height: 1, pixels: vec![[value; 4]] }, millis: 0.0 }
    }

    #[test]
    fn recent_renders_keep_the_most_recently_used() {
        let mut recent = Recent::new(2);
        let [a, b, c] = [1, 2, 3].map(ContentKey);
        recent.insert(a, rendered(1.0));
        recent.insert(b, rendered(2.0));
        // Asking for `a` makes `b` the least recently used, which `c` then pushes out.
        assert_eq!(recent.get(a).map(|r| r.image.pixels[0][0]), Some(1.0));
        recent.insert(c, rendered(3.0));
        assert_eq!(recent.len(), 2);
        assert!(recent.get(b).is_none());
        assert_eq!(recent.get(a).map(|r| r.image.pixels[0][0]), Some(1.0));
        assert_eq!(recent.get(c).map(|r| r.image.pixels[0][0]), Some(3.0));
        // Inserting a kept key again replaces it without growing.
        recent.insert(c, rendered(4.0));
        assert_eq!((recent.len(), recent.get(c).map(|r| r.image.pixels[0][0])), (2, Some(4.0)));
    }

    #[test]
    fn keys_separate_fields_and_renders_survive_the_disk() {
        let key = |parts: &[&str]| {
            let mut h = KeyHasher::new("test");
            parts.iter().for_each(|p| h.str(p));
            h.finish()
        };
        assert_ne!(key(&["ab", "c"]), key(&["a", "bc"]));
        assert_eq!(key(&["ab", "c"]), key(&["ab", "c"]));

        let dir = std::env::temp_dir().join(format!("shadelab-cache-test-{}", std::process::id()));
        let image = FloatImage {
            width: 3,
            height: 1,
            pixels: vec![[0.25, -1.0, 1e4, 1.0], [f32::NAN, 0.0, 0.1, 1.0], [0.9, 0.9, 0.9, 1.0]],
        };
        let file = dir.join(format!("{}.png", key(&["x"])));
        store(&file, &image, 12.5).unwrap();
        let (back, millis) = load(&file).unwrap();
        assert_eq!(millis, 12.5);
        for (a, b) in image.pixels.iter().zip(&back.pixels) {
            for (x, y) in a.iter().zip(b) {
                let h = half::f16::from_f32(*x).to_f32();
                assert!(h.to_bits() == y.to_bits() || (h.is_nan() && y.is_nan()), "{x} came back as {y}");
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
