//! The files in assets/ are exactly what the generator produces: nothing hand-edited, nothing
//! stale, nothing left over. Regenerate with `cargo run -p shadelab-assets`.

use shadelab_assets::{Asset, Stale, all_assets, check, default_assets_dir};

#[test]
fn committed_assets_match_the_generator() {
    let stale = check(&default_assets_dir(), &all_assets());
    assert!(stale.is_empty(), "assets/ is not the generator's output ({stale:?}); run `cargo run -p shadelab-assets`");
}

/// The check itself, on a copy: an edited byte, a missing file and a leftover file each show.
#[test]
fn an_edited_a_missing_and_a_leftover_file_are_each_found() {
    let assets: Vec<Asset> = ["meshes/a.obj", "textures/b.png", "textures/c/px.png"]
        .into_iter()
        .map(|path| Asset { relative_path: path.into(), contents: path.as_bytes().to_vec() })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    for asset in &assets {
        let path = dir.path().join(&asset.relative_path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, &asset.contents).unwrap();
    }
    assert_eq!(check(dir.path(), &assets), []);
    let (edited, missing) = (dir.path().join(&assets[0].relative_path), dir.path().join(&assets[1].relative_path));
    let mut bytes = std::fs::read(&edited).unwrap();
    bytes[0] ^= 1;
    std::fs::write(&edited, bytes).unwrap();
    std::fs::remove_file(&missing).unwrap();
    let leftover = dir.path().join("textures/old/px.png");
    std::fs::create_dir_all(leftover.parent().unwrap()).unwrap();
    std::fs::write(&leftover, b"").unwrap();
    assert_eq!(
        check(dir.path(), &assets),
        [Stale::OutOfDate(edited), Stale::OutOfDate(missing), Stale::Extra(leftover)]
    );
}
