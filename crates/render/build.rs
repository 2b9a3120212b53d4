//! Fingerprints the renderer: a hash of every file under `src/` (Rust and WGSL) and of the
//! workspace's `Cargo.lock`, so that caches of renders can tell a renderer that draws
//! differently from the one that filled them, whatever the version number says.

use std::path::{Path, PathBuf};

fn main() {
    let here = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    collect(&here.join("src"), &mut files);
    files.push(here.join("../../Cargo.lock"));
    files.sort();
    // FNV-1a, 64 bits: stable across toolchains, which std's hashers are not.
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for file in &files {
        let relative = file.strip_prefix(&here).unwrap_or(file);
        for byte in relative.to_string_lossy().bytes().chain([0]).chain(std::fs::read(file).unwrap_or_default()) {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("cargo:rustc-env=SHADELAB_RENDER_FINGERPRINT={hash:016x}");
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=../../Cargo.lock");
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect(&path, out);
        } else {
            out.push(path);
        }
    }
}
