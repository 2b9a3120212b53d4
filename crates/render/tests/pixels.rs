//! The reference's pixels in every lab, view and switch against golden hashes: a change to the
//! renderer that is meant to move no pixel (a refactor, a new lab, a faster path) moves none.
//! The hashes hold for one adapter and driver, recorded in the file's first line; on another
//! the test says so and compares nothing. `UPDATE_GOLDEN=1 cargo test -p shadelab-render
//! --test pixels` rewrites the file after a change that is meant to move pixels.

mod common;

use common::{gpu, renderer, root};
use shadelab_render::scene::Sampling;
use shadelab_render::{Control, Crop, Lab, Msaa, RenderError, RenderRequest, Scene};

/// FNV-1a over the bits of every channel: stable across toolchains and machines.
fn hash(pixels: &[[f32; 4]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in pixels.iter().flatten().flat_map(|c| c.to_bits().to_le_bytes()) {
        h = (h ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Every picture a lab makes: the final image and each of its views, and the final image with
/// each of its switches on and with multisampling off.
fn cases(lab: Lab, scene: &Scene) -> Vec<(String, RenderRequest)> {
    let base = RenderRequest::new(scene, 160, 120, 1.5);
    let mut cases = vec![("final".to_owned(), base.clone())];
    for view in lab.spec().views {
        cases.push((format!("{:?}", view.view), RenderRequest { view: view.view, ..base.clone() }));
    }
    cases.push(("no-msaa".to_owned(), RenderRequest { msaa: Msaa::Off, ..base.clone() }));
    for &control in lab.spec().controls {
        let mut r = base.clone();
        match control {
            Control::Pcf => r.pcf = Some(!scene.light.as_ref().and_then(|l| l.shadow.as_ref()).is_some_and(|s| s.pcf)),
            // A view, drawn above with the others.
            Control::DepthMap => continue,
            Control::Mipmaps => r.sampling = Some(Sampling { mipmaps: true, anisotropy: 1 }),
            Control::Anisotropy => r.sampling = Some(Sampling { mipmaps: true, anisotropy: 16 }),
            Control::MipLevelColours => {
                r.mip_debug = true;
                r.sampling = Some(Sampling { mipmaps: true, anisotropy: 1 });
            }
        }
        cases.push((format!("{control:?}"), r));
    }
    cases
}

#[test]
fn the_reference_renders_the_golden_pixels() {
    let adapter = gpu().summary().to_string();
    let mut lines = vec![format!("adapter: {adapter}")];
    for &lab in Lab::ALL {
        let scene = Scene::load(&root().join("tasks/scenes").join(format!("{}.json", lab.spec().scene))).unwrap();
        let mut renderer = renderer(scene.clone(), "solutions");
        for (name, request) in cases(lab, &scene) {
            let frame = renderer.render(&request).unwrap_or_else(|e| panic!("{lab} {name}: {e}"));
            lines.push(format!("{lab} {name} {:016x}", hash(&frame.image.pixels)));
        }
    }
    let text = lines.join("\n") + "\n";
    let path = root().join("crates/render/tests/pixels.txt");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &text).unwrap();
        return;
    }
    let golden = std::fs::read_to_string(&path).unwrap();
    if golden.lines().next() != lines.first().map(String::as_str) {
        println!("skipped: the golden pixels are of {}, this is {adapter}", golden.lines().next().unwrap_or("nothing"));
        return;
    }
    let changed: Vec<&str> = text.lines().filter(|l| !golden.lines().any(|g| g == *l)).collect();
    assert!(
        changed.is_empty(),
        "pixels differ from {} (UPDATE_GOLDEN=1 rewrites it):\n{}",
        path.display(),
        changed.join("\n")
    );
    assert_eq!(golden.lines().count(), text.lines().count(), "the golden file lists other pictures");
}

/// A cropped request draws the part of the whole picture it names: every lab, view and switch,
/// a part off every edge. Moving the projection to the part's pixels changes vertex positions
/// by rounding alone, so a pixel may differ visibly (by more than one step of an 8-bit
/// display) only where an edge runs through it, at most 1 in 200; and in the star field under
/// 16x anisotropic filtering, whose footprint follows the derivatives' last bits, 1 in 20.
#[test]
fn a_cropped_picture_is_the_part_of_the_whole_it_names() {
    let crop = Crop { x: 38, y: 20, width: 91, height: 71 };
    let area = (crop.width * crop.height) as usize;
    for &lab in Lab::ALL {
        let scene = Scene::load(&root().join("tasks/scenes").join(format!("{}.json", lab.spec().scene))).unwrap();
        let mut renderer = renderer(scene.clone(), "solutions");
        for (name, request) in cases(lab, &scene) {
            let whole = renderer.render(&request).unwrap().image;
            let part = renderer.render(&RenderRequest { crop: Some(crop), ..request.clone() }).unwrap().image;
            assert_eq!([part.width, part.height], [crop.width, crop.height], "{lab} {name}");
            let visible = (0..crop.height)
                .flat_map(|y| (0..crop.width).map(move |x| (x, y)))
                .filter(|&(x, y)| {
                    let (a, b) = (whole.pixel(crop.x + x, crop.y + y), part.pixel(x, y));
                    a.iter().zip(b).any(|(a, b)| (a - b).abs() > 1.0 / 255.0)
                })
                .count();
            let allowed = if lab.name() == "envmap" && name == "Anisotropy" { area / 20 } else { area / 200 };
            assert!(visible <= allowed, "{lab} {name}: {visible} of {area} pixels differ visibly from the whole's");
        }
        // A part must start at even pixels and lie within the picture.
        let request = RenderRequest::new(&scene, 160, 120, 1.5);
        for bad in [Crop { x: 1, ..crop }, Crop { y: 3, ..crop }, Crop { width: 0, ..crop }, Crop { x: 100, ..crop }] {
            let result = renderer.render(&RenderRequest { crop: Some(bad), ..request.clone() });
            assert!(matches!(result, Err(RenderError::Crop { .. })), "{lab} {bad:?}");
        }
    }
}
