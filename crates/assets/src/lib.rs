//! The generator of every mesh (and, later, every image) that shadelab ships in `assets/`.
//!
//! Nothing in `assets/` is drawn by hand or copied: each file is the output of a function here,
//! written by the `shadelab-assets` binary, and a test checks that the committed files are
//! exactly what the generator produces today.

pub mod cube;
pub mod figure;
pub mod mesh;
pub mod shapes;
pub mod ship;
pub mod starfield;
pub mod textures;

use std::path::{Path, PathBuf};

/// One generated file: where it goes under `assets/` and its bytes.
pub struct Asset {
    pub relative_path: PathBuf,
    pub contents: Vec<u8>,
}

/// Every asset the project ships, generated in memory.
pub fn all_assets() -> Vec<Asset> {
    let meshes = [
        ("figure", figure::humanoid(), "humanoid figure, 3.9 units tall, feet at y = 0, facing -z"),
        ("plane", shapes::plane(4), "unit plane in xz at y = 0, normal +y, uv 0..1"),
        ("sphere", shapes::uv_sphere(24, 16), "unit sphere"),
        ("sky_sphere", shapes::uv_sphere(48, 24).flipped(), "unit sphere facing inwards, seen from inside"),
        ("ship", ship::ship(), "space ship, 7 x 0.6 x 2.8, nose towards +x"),
    ];
    let mut assets: Vec<Asset> = meshes
        .into_iter()
        .map(|(name, mesh, what)| Asset {
            relative_path: Path::new("meshes").join(format!("{name}.obj")),
            contents: mesh.to_obj(what).into_bytes(),
        })
        .collect();
    for (face, image) in cube::FACE_NAMES.iter().zip(starfield::faces(starfield::FACE_SIZE)) {
        assets.push(Asset {
            relative_path: Path::new("textures/starfield").join(format!("{face}.png")),
            contents: png(&image),
        });
    }
    for (face, image) in cube::FACE_NAMES.iter().zip(cube::direction_faces(cube::DIRECTION_FACE_SIZE)) {
        assets.push(Asset {
            relative_path: Path::new("textures/directions").join(format!("{face}.png")),
            contents: png(&image),
        });
    }
    assets.push(Asset {
        relative_path: "textures/checkerboard.png".into(),
        contents: png(&textures::checkerboard(512, 8)),
    });
    assets
        .push(Asset { relative_path: "textures/bumps.png".into(), contents: png(&textures::bump_normal_map(256, 4)) });
    assets
}

/// What differs between a folder and the generator's output.
#[derive(Debug, PartialEq, Eq)]
pub enum Stale {
    /// A generated file that is not there, or whose bytes differ.
    OutOfDate(PathBuf),
    /// A file in the folder that the generator does not write (a renamed or removed asset's
    /// leftover, a hand-added file): the renderer could still load it.
    Extra(PathBuf),
}

/// Compares `root` with `assets`, file by file: every generated file present with its bytes,
/// and no other file.
pub fn check(root: &Path, assets: &[Asset]) -> Vec<Stale> {
    let mut out: Vec<Stale> = assets
        .iter()
        .filter(|a| std::fs::read(root.join(&a.relative_path)).ok().as_deref() != Some(&a.contents[..]))
        .map(|a| Stale::OutOfDate(root.join(&a.relative_path)))
        .collect();
    let generated: std::collections::BTreeSet<PathBuf> = assets.iter().map(|a| root.join(&a.relative_path)).collect();
    let mut stack = vec![root.to_path_buf()];
    let mut extra = Vec::new();
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for path in entries.filter_map(|e| e.ok().map(|e| e.path())) {
            if path.is_dir() {
                stack.push(path);
            } else if !generated.contains(&path) {
                extra.push(Stale::Extra(path));
            }
        }
    }
    extra.sort_by(|a, b| format!("{a:?}").cmp(&format!("{b:?}")));
    out.extend(extra);
    out
}

/// PNG bytes; the encoder is deterministic, so the bytes are too.
fn png<P: image::PixelWithColorType>(image: &image::ImageBuffer<P, Vec<P::Subpixel>>) -> Vec<u8>
where
    [P::Subpixel]: image::EncodableLayout,
{
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write_to(&mut bytes, image::ImageFormat::Png).expect("PNG encoding into memory cannot fail");
    bytes.into_inner()
}

/// The `assets/` folder of this checkout.
pub fn default_assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}
