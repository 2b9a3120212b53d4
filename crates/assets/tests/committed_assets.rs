//! The files in assets/ are exactly what the generator produces: nothing hand-edited, nothing
//! stale. Regenerate with `cargo run -p shadelab-assets`.

#[test]
fn committed_assets_match_the_generator() {
    let root = shadelab_assets::default_assets_dir();
    for asset in shadelab_assets::all_assets() {
        let path = root.join(&asset.relative_path);
        let committed = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{} missing ({e}); run `cargo run -p shadelab-assets`", path.display()));
        assert!(
            committed == asset.contents,
            "{} differs from the generator's output; run `cargo run -p shadelab-assets`",
            path.display()
        );
    }
}
