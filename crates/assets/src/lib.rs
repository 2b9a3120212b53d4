//! The generator of every mesh (and, later, every image) that shadelab ships in `assets/`.
//!
//! Nothing in `assets/` is drawn by hand or copied: each file is the output of a function here,
//! written by the `shadelab-assets` binary, and a test checks that the committed files are
//! exactly what the generator produces today.

pub mod figure;
pub mod mesh;
pub mod shapes;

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
    ];
    meshes
        .into_iter()
        .map(|(name, mesh, what)| Asset {
            relative_path: Path::new("meshes").join(format!("{name}.obj")),
            contents: mesh.to_obj(what).into_bytes(),
        })
        .collect()
}

/// The `assets/` folder of this checkout.
pub fn default_assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}
