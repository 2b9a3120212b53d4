//! Extreme scenes (`tasks/scenes/extreme/`), each with its expected behaviour, on the
//! reference: every picture is read back as float and has no NaN or Inf pixel (a host matrix
//! that is not finite fails the render), and the shadow term is checked against exact
//! ray-cast visibility where the lab's policy says what it must be.

use glam::DMat4;
use shadelab_render::Lab;
use shadelab_render::scene::FrameState;
use shadelab_render::shader::ShaderSet;
use shadelab_render::{FloatImage, Gpu, Msaa, RenderRequest, Renderer, Scene, View, workspace_root};
use shadelab_sweep::shadow::{Truth, classify, truth};
use std::sync::OnceLock;

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)"))
}

fn reference() -> ShaderSet {
    shadow_lab().load(&workspace_root().join("solutions")).unwrap()
}

fn extreme(name: &str) -> Scene {
    Scene::load(&workspace_root().join("tasks/scenes/extreme").join(format!("{name}.json"))).unwrap()
}

fn standard() -> Scene {
    let mut scene = Scene::load(&workspace_root().join("tasks/scenes/shadow.json")).unwrap();
    scene.light.as_mut().unwrap().orbit_deg_per_s = 0.0;
    scene
}

const TIME: f64 = 1.0;

/// Renders every view of `scene` at the sweep's picture size (and 1 x 1), asserting finite
/// pixels; returns the final picture and the shadow term.
fn finite_renders(scene: &Scene) -> (FloatImage, FloatImage) {
    let mut r = Renderer::new(gpu(), scene.clone(), &workspace_root().join("assets")).unwrap();
    r.set_shaders(&reference()).unwrap();
    let (w, h) = shadelab_sweep::shadow::PICTURE;
    let mut images = Vec::new();
    for (width, height) in [(w, h), (1, 1)] {
        for view in [View::Final, View::ShadowTerm, View::DepthMap] {
            let mut request = RenderRequest::new(scene, width, height, TIME);
            request.msaa = Msaa::Off;
            request.view = view;
            let frame = r.render(&request).unwrap_or_else(|e| panic!("{}: {e}", scene.name));
            assert_eq!(frame.image.non_finite_count(), 0, "{}: {view:?} at {width}x{height}", scene.name);
            images.push(frame.image);
        }
    }
    let mut images = images.into_iter();
    (images.next().unwrap(), images.next().unwrap())
}

fn judged(name: &str, scene: &Scene) -> (Truth, usize, usize, usize) {
    let t = truth(gpu(), &workspace_root(), scene, &reference(), TIME).unwrap();
    let c = classify(&t, &t.term);
    let (pixels, false_shadow, missing) = (c.pixels, c.false_shadow, c.missing_shadow);
    println!("{name}: {pixels} judged pixels, {false_shadow} false shadow, {missing} missing shadow");
    (t, pixels, false_shadow, missing)
}

#[test]
fn a_light_straight_above_the_caster_gives_its_shadow_below_it() {
    let scene = extreme("light-above");
    finite_renders(&scene);
    let (_, pixels, false_shadow, missing) = judged("light above", &scene);
    assert!(pixels > 10_000);
    // Measured on lavapipe: 7 false and 13 missing of 26 187; the bound is three times that.
    assert!(false_shadow + missing <= 60, "{false_shadow} + {missing} of {pixels}");
}

#[test]
fn a_low_sun_keeps_acne_bounded() {
    // The floor grazes the light (n.l < 0.1) and is not judged at 1 and 5 degrees; the
    // figure's sides are. Shadows longer than the light's frustum are cut off by the policy
    // (outside the frustum is lit), so only false shadow is bounded here.
    // Measured on lavapipe: 2, 3 and 3 false-shadow pixels of about 24 000; the bound is a
    // few times that, far below the hundreds acne gives.
    for name in ["sun-1deg", "sun-5deg", "sun-30deg"] {
        let scene = extreme(name);
        finite_renders(&scene);
        let (_, pixels, false_shadow, _) = judged(name, &scene);
        assert!(pixels > 20_000, "{name}");
        assert!(false_shadow <= 12, "{name}: {false_shadow} of {pixels}");
    }
}

#[test]
fn surfaces_facing_away_from_the_light_get_no_direct_light() {
    // The light is below the floor, so the floor's top faces away from it: ambient only.
    let scene = extreme("light-below");
    let (lit, _) = finite_renders(&scene);
    let mut dark = scene.clone();
    let light = dark.light.as_mut().unwrap();
    light.diffuse = [0.0; 3];
    light.specular = [0.0; 3];
    let (ambient, _) = finite_renders(&dark);
    let t = truth(gpu(), &workspace_root(), &scene, &reference(), TIME).unwrap();
    let floor: Vec<usize> = (0..t.visibility.world.len())
        .filter(|&i| t.visibility.world[i].is_some_and(|p| (p.y + 1.5).abs() < 1e-3))
        .collect();
    assert!(floor.len() > 10_000, "{} floor pixels", floor.len());
    for &i in &floor {
        let (a, b) = (lit.pixels[i], ambient.pixels[i]);
        assert!((0..3).all(|c| (a[c] - b[c]).abs() < 2e-3), "pixel {i}: {a:?} lit, {b:?} ambient only");
    }
}

#[test]
fn a_caster_straddling_the_near_plane_neither_breaks_nor_floods_the_map() {
    let scene = extreme("near-plane");
    finite_renders(&scene);
    let (_, pixels, false_shadow, missing) = judged("near plane", &scene);
    // What is nearer the light than its near plane is not in the map and casts no shadow
    // (missing shadow under the head); nothing else goes wrong.
    assert!(pixels > 10_000);
    // Measured: 5 false shadow (acne) and 218 missing (the head's shadow) of 24 941.
    assert!(false_shadow <= 20, "{false_shadow} false shadow of {pixels}");
    assert!((100..=400).contains(&missing), "the clipped head casts no shadow: {missing} missing");
}

#[test]
fn receivers_outside_the_light_frustum_and_behind_the_light_are_lit() {
    let scene = extreme("narrow-light");
    finite_renders(&scene);
    let t = truth(gpu(), &workspace_root(), &scene, &reference(), TIME).unwrap();
    let state = FrameState::at(&scene, TIME, 4.0 / 3.0).unwrap();
    let light = state.light.as_ref().unwrap();
    let light_clip = light.projection * DMat4::look_at_rh(light.position, light.target, light.up);
    let (mut outside, mut behind) = ([0usize; 4], 0);
    for (i, world) in t.visibility.world.iter().enumerate() {
        let (Some(p), true) = (world, t.visibility.judged[i]) else { continue };
        let c = light_clip * p.extend(1.0);
        let side = if c.w <= 0.0 {
            behind += 1;
            None
        } else {
            let (x, y) = (c.x / c.w, c.y / c.w);
            [x < -1.0, x > 1.0, y < -1.0, y > 1.0].iter().position(|&o| o)
        };
        if c.w > 0.0 && side.is_none() {
            continue; // inside: judged by the other tests
        }
        if let Some(s) = side {
            outside[s] += 1;
        }
        assert_eq!(t.term.pixels[i][0], 1.0, "pixel {i} at {p} (light clip {c}) must be lit");
    }
    println!("outside the light frustum: {outside:?} (left, right, bottom, top), behind the light: {behind}");
    assert!(outside.iter().all(|&n| n > 100) && behind > 100, "every side is seen: {outside:?}, {behind}");
}

#[test]
fn a_16_texel_map_is_coarse_and_an_8192_one_is_exact() {
    let coarse = extreme("map-16");
    finite_renders(&coarse);
    let (_, pixels, false_shadow, missing) = judged("16x16", &coarse);
    // Measured: 189 + 57 of 24 154 (1%); coarse, not broken: under 2%, and not exact.
    assert!(((false_shadow + missing) as f64) < 0.02 * pixels as f64, "{false_shadow} + {missing} of {pixels}");
    assert!(false_shadow + missing > 50, "a 16-texel map cannot be exact: {false_shadow} + {missing}");
    let fine = extreme("map-8192");
    finite_renders(&fine);
    let (_, pixels, false_shadow, missing) = judged("8192x8192", &fine);
    // Measured: none of 24 154.
    assert!(false_shadow + missing <= 5, "{false_shadow} + {missing} of {pixels}");
}

fn flip_mean(a: &FloatImage, b: &FloatImage) -> f32 {
    shadelab_grade::metric::flip_mean(&a.to_rgba8(), &b.to_rgba8())
}

#[test]
fn an_extreme_camera_range_and_a_far_origin_change_nothing_visible() {
    let (normal, normal_term) = finite_renders(&standard());
    let (range, _) = finite_renders(&extreme("camera-range"));
    let mean = flip_mean(&normal, &range);
    println!("camera near 1e-4, far 1e5: FLIP mean {mean:.5} against near 0.01, far 100");
    // Measured: under 0.00001.
    assert!(mean < 0.0005, "{mean}");

    // Host matrices in f64 with rigid view inverses: 1e4 units out, the picture is the same.
    let (far, far_term) = finite_renders(&extreme("far-from-origin"));
    let mean = flip_mean(&normal, &far);
    let differing = normal_term.pixels.iter().zip(&far_term.pixels).filter(|(a, b)| (a[0] - b[0]).abs() > 0.5).count();
    println!("1e4 units from the origin: FLIP mean {mean:.5}, {differing} shadow-term pixels differ");
    // Measured: FLIP 0.00001 and one shadow-term pixel of 120 000.
    assert!(mean < 0.0005, "{mean}");
    assert!(differing <= 10, "{differing} shadow-term pixels differ");
    let state = FrameState::at(&extreme("far-from-origin"), TIME, 4.0 / 3.0).unwrap();
    let rigid = state.view * state.inv_view;
    assert!(rigid.abs_diff_eq(DMat4::IDENTITY, 1e-9), "the view inverse is exact: {rigid}");
}

/// The shadow lab, which these tests exercise.
fn shadow_lab() -> Lab {
    Lab::from_name("shadow").expect("the shadow lab is registered")
}
