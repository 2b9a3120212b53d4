//! The reference's pixels in every lab, view and switch against golden ones: a change to the
//! renderer that is meant to move no pixel (a refactor, a new lab, a faster path) moves none.
//!
//! Two records, both committed: `pixels.txt`, a hash of every picture's float bits on the
//! adapter and driver its first line names, compared exactly there; and `pixels/*.png`, each
//! picture as it is displayed (8 bits a channel), compared on every adapter within [`TOLERANCE`], so
//! that another driver, another CPU's vector width or a GPU still judges the renderer. The
//! tolerance allows what rasterizers may do otherwise: an edge's coverage, a texture footprint's
//! last bits. `UPDATE_GOLDEN=1 cargo test -p shadelab-render --test pixels` rewrites both after
//! a change that is meant to move pixels.

mod common;

use common::{gpu, renderer, root};
use image::RgbaImage;
use shadelab_render::scene::Sampling;
use shadelab_render::texture::SharedTextures;
use shadelab_render::{ColourTarget, Control, Crop, Lab, Msaa, RenderError, RenderRequest, Renderer, Scene};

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

/// When a displayed picture counts as its golden one on any adapter.
struct Tolerance {
    /// A pixel differs when a channel of its 8-bit colour is more than this many steps off:
    /// more than the rounding of a value computed in another order.
    step: u8,
    /// At most this share of the pixels may differ: where an edge crosses a pixel, its
    /// coverage (and so its multisampled colour) is the rasterizer's.
    fraction: f64,
    /// The same where the texture footprint is the implementation's to choose: mipmapped and
    /// anisotropic lookups, whose level of detail Vulkan and WebGPU allow to be approximated
    /// (llvmpipe's GL picks other levels than its Vulkan for 2.7% of the mipmapped star field).
    filtered_fraction: f64,
}

/// Measured with llvmpipe's GL against lavapipe's golden pictures: 0% of pixels differ but in
/// the mipmapped environment lab (2.7%). A change that moves pixels everywhere, such as the
/// shadow lab's diffuse and specular terms dimmed by a tenth, makes 9.6% differ and fails; one
/// that moves only edges, such as PCF's kernel twice as wide (0.8%), is caught by the exact
/// hashes only.
const TOLERANCE: Tolerance = Tolerance { step: 1, fraction: 0.03, filtered_fraction: 0.15 };

/// The pixels of `picture` that differ from `golden` by more than the tolerance's step.
fn differing(golden: &RgbaImage, picture: &RgbaImage) -> usize {
    golden
        .pixels()
        .zip(picture.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(a, b)| a.abs_diff(b) > TOLERANCE.step))
        .count()
}

/// The golden pictures' folder.
fn golden_dir() -> std::path::PathBuf {
    root().join("crates/render/tests/pixels")
}

/// The golden picture's file: `pixels/shadow-ShadowTerm.png`.
fn golden_png(lab: Lab, name: &str) -> std::path::PathBuf {
    golden_dir().join(format!("{lab}-{name}.png"))
}

#[test]
fn the_reference_renders_the_golden_pixels() {
    let adapter = gpu().summary().to_string();
    let mut lines = vec![format!("adapter: {adapter}")];
    let mut pictures = Vec::new();
    for &lab in Lab::ALL {
        let scene = Scene::load(&root().join("tasks/scenes").join(format!("{}.json", lab.spec().scene))).unwrap();
        let mut renderer = renderer(scene.clone(), "solutions");
        for (name, request) in cases(lab, &scene) {
            let frame = renderer.render(&request).unwrap_or_else(|e| panic!("{lab} {name}: {e}"));
            lines.push(format!("{lab} {name} {:016x}", hash(&frame.image.pixels)));
            // Mipmapped lookups (with or without anisotropy) leave the footprint to the adapter.
            let filtered = request.sampling.is_some_and(|s| s.mipmaps);
            pictures.push((lab, name, filtered, frame.image.to_rgba8()));
        }
    }
    let text = lines.join("\n") + "\n";
    let path = root().join("crates/render/tests/pixels.txt");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &text).unwrap();
        let _ = std::fs::remove_dir_all(golden_dir());
        std::fs::create_dir_all(golden_dir()).unwrap();
        for (lab, name, _, picture) in &pictures {
            picture.save(golden_png(*lab, name)).unwrap();
        }
        return;
    }

    // Every adapter: each displayed picture within the tolerance of its golden one.
    let mut failures = Vec::new();
    for (lab, name, filtered, picture) in &pictures {
        let file = golden_png(*lab, name);
        let golden =
            image::open(&file).unwrap_or_else(|e| panic!("{}: {e} (UPDATE_GOLDEN=1 writes it)", file.display()));
        let golden = golden.to_rgba8();
        assert_eq!(golden.dimensions(), picture.dimensions(), "{}", file.display());
        let share = differing(&golden, picture) as f64 / f64::from(picture.width() * picture.height());
        let allowed = if *filtered { TOLERANCE.filtered_fraction } else { TOLERANCE.fraction };
        println!(
            "{lab} {name}: {:.2}% of pixels more than {} steps off (at most {:.0}%)",
            share * 100.0,
            TOLERANCE.step,
            allowed * 100.0
        );
        if share > allowed {
            failures.push(format!("{lab} {name}: {:.2}% of pixels differ from {}", share * 100.0, file.display()));
        }
    }
    assert!(failures.is_empty(), "on {adapter}, pictures differ from their golden ones:\n{}", failures.join("\n"));
    let golden = std::fs::read_to_string(&path).unwrap();
    assert_eq!(golden.lines().count(), text.lines().count(), "the golden file lists other pictures");

    // The adapter the hashes were made on: every float bit as it was.
    if golden.lines().next() == lines.first().map(String::as_str) {
        let changed: Vec<&str> = text.lines().filter(|l| !golden.lines().any(|g| g == *l)).collect();
        assert!(
            changed.is_empty(),
            "pixels differ from {} (UPDATE_GOLDEN=1 rewrites it):\n{}",
            path.display(),
            changed.join("\n")
        );
    } else {
        println!(
            "the exact hashes are of {}; on {adapter} the pictures were held to the tolerance only",
            golden.lines().next().unwrap_or("nothing")
        );
    }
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

/// A renderer drawing into an 8-bit display target ([`ColourTarget::Display`], the page's)
/// shows what the float target shows: every lab, view and switch. Without multisampling each
/// channel is within one 8-bit step of the float picture's display bytes (they round once or
/// twice: the float target keeps half floats). With it, the display target clamps each sample
/// to [0, 1] before the samples are averaged, and the float target after: where an edge's
/// samples lie outside that range (the signed direction views, highlights above 1) the
/// pictures may differ by more, in at most [`CLAMPED_EDGES`] of the pixels.
#[test]
fn a_display_target_shows_the_float_targets_picture() {
    const CLAMPED_EDGES: f64 = 0.02;
    let textures = SharedTextures::new(gpu());
    for &lab in Lab::ALL {
        let scene = Scene::load(&root().join("tasks/scenes").join(format!("{}.json", lab.spec().scene))).unwrap();
        let mut float = renderer(scene.clone(), "solutions");
        let mut display =
            Renderer::sharing_for(&textures, scene.clone(), &root().join("assets"), ColourTarget::Display).unwrap();
        display.load_shaders(&root().join("solutions")).unwrap();
        let mut cases = cases(lab, &scene);
        // Each case also without multisampling, where nothing is clamped before averaging.
        let single: Vec<_> = cases
            .iter()
            .map(|(name, r)| (format!("{name} (no MSAA)"), RenderRequest { msaa: Msaa::Off, ..r.clone() }))
            .collect();
        cases.extend(single);
        for (name, request) in cases {
            let (wanted, _) = float.render_rgba8(&request).unwrap();
            let (shown, _) = display.render_rgba8(&request).unwrap();
            assert_eq!(shown.dimensions(), wanted.dimensions(), "{lab} {name}");
            let off = wanted
                .pixels()
                .zip(shown.pixels())
                .filter(|(a, b)| a.0.iter().zip(b.0).any(|(a, b)| a.abs_diff(b) > 1));
            let share = off.count() as f64 / f64::from(shown.width() * shown.height());
            let allowed = if request.msaa == Msaa::Off { 0.0 } else { CLAMPED_EDGES };
            println!("{lab} {name}: {:.2}% of pixels more than a step off the float picture's", share * 100.0);
            assert!(share <= allowed, "{lab} {name}: {:.2}% of pixels more than a step off", share * 100.0);
            // The float readback of a display picture is its bytes.
            let frame = display.render(&request).unwrap();
            assert_eq!(frame.image.to_rgba8(), shown, "{lab} {name}");
        }
    }
}
