//! Keys of renders by the content of everything that determines them, and renders kept on
//! disk under those keys.
//!
//! A key hashes (with xxh3-128, stable across toolchains and machines) the renderer's
//! fingerprint, the adapter, all shader text the modules are composed of, the scene's
//! description, the bytes of every asset it reads and the request. Change any of them — a
//! scene's bias, a mesh, the framework's WGSL, the renderer — and the key changes, so a cache
//! never serves a render of something else.

use shadelab_render::FloatImage;
use std::fmt;
use std::path::Path;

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
pub fn store(file: &Path, image: &FloatImage, millis: f64) -> Result<(), String> {
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    let bits: Vec<u16> = image.pixels.iter().flat_map(|p| p.map(|c| half::f16::from_f32(c).to_bits())).collect();
    let png = image::ImageBuffer::<image::Rgba<u16>, Vec<u16>>::from_raw(image.width, image.height, bits)
        .ok_or("the image's size does not match its pixels")?;
    // Written under another name and renamed, so that a process of the batch that reads the
    // cache at the same moment never sees half a file.
    let partial = file.with_extension(format!("{}.partial", std::process::id()));
    png.save_with_format(&partial, image::ImageFormat::Png).map_err(|e| e.to_string())?;
    std::fs::rename(&partial, file).map_err(|e| e.to_string())?;
    std::fs::write(file.with_extension("ms"), millis.to_string()).map_err(|e| e.to_string())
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
