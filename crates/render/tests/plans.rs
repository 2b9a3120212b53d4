//! Each scene's plan (passes, textures, bytes) against golden files, and the planner leaving
//! out what the picture does not need without changing a pixel.
//! `UPDATE_GOLDEN=1 cargo test -p shadelab-render --test plans` rewrites the files.

mod common;

use common::{gpu, renderer, request, root, shadow_scene};
use shadelab_render::plan::{Pass, Plan};
use shadelab_render::scene::{Camera, Sampling};
use shadelab_render::shader::{ShaderSet, SourceFile};
use shadelab_render::texture::SharedTextures;
use shadelab_render::texture::TextureData;
use shadelab_render::{Msaa, RenderRequest, Renderer, Renderers, Scene, View};

fn scene(name: &str) -> Scene {
    Scene::load(&root().join("tasks/scenes").join(format!("{name}.json"))).unwrap()
}

/// The plan the renderer would follow, made without a device (as `shadelab-render --plan`).
fn plan(scene: &Scene, request: &RenderRequest) -> Plan {
    let texture = scene.texture.as_ref().map(|t| TextureData::load(&root().join("assets"), &t.source).unwrap().size);
    let sampling = request.sampling.or(scene.texture.as_ref().map(|t| t.sampling)).unwrap_or_default();
    Plan::new(scene, request, sampling, texture, Default::default())
}

fn no_receivers(mut scene: Scene) -> Scene {
    scene.objects.iter_mut().for_each(|o| o.receives_shadow = false);
    scene
}

/// A golden file's name, its scene and how its request differs from the default.
type Case = (&'static str, Scene, Box<dyn Fn(&mut RenderRequest)>);

#[test]
fn plans_match_the_golden_files() {
    let cases: Vec<Case> = vec![
        ("shadow-final", scene("shadow"), Box::new(|_| {})),
        ("shadow-depth-map", scene("shadow"), Box::new(|r| r.view = View::DepthMap)),
        ("shadow-term", scene("shadow"), Box::new(|r| r.view = View::ShadowTerm)),
        ("shadow-no-msaa", scene("shadow"), Box::new(|r| r.msaa = Msaa::Off)),
        ("shadow-no-receivers", no_receivers(scene("shadow")), Box::new(|_| {})),
        ("envmap-final", scene("envmap"), Box::new(|_| {})),
        (
            "envmap-mipmaps",
            scene("envmap"),
            Box::new(|r| r.sampling = Some(Sampling { mipmaps: true, anisotropy: 16 })),
        ),
        ("filtering-final", scene("filtering"), Box::new(|_| {})),
        ("filtering-mip-debug", scene("filtering"), Box::new(|r| r.mip_debug = true)),
    ];
    let mut stale = Vec::new();
    for (name, scene, adjust) in cases {
        let mut r = RenderRequest::new(&scene, 800, 600, 0.0);
        adjust(&mut r);
        let text = plan(&scene, &r).to_string();
        let path = root().join("crates/render/tests/plans").join(format!("{name}.txt"));
        if std::env::var_os("UPDATE_GOLDEN").is_some() {
            std::fs::write(&path, &text).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            stale.push(format!("{}:\n{text}", path.display()));
        }
    }
    assert!(
        stale.is_empty(),
        "plans differ from the golden files (UPDATE_GOLDEN=1 rewrites them):\n{}",
        stale.join("\n")
    );
}

#[test]
fn shadows_nobody_receives_cost_no_pass_and_no_map_and_change_no_pixel() {
    // Nothing in the scene shows a shadow: the planner leaves out the shadow pass and map...
    let full = shadow_scene();
    let unseen = no_receivers(shadow_scene());
    let r = request(&full, 1.0);
    let (full_plan, unseen_plan) = (plan(&full, &r), plan(&unseen, &r));
    assert!(full_plan.has_shadow_map() && !unseen_plan.has_shadow_map());
    assert_eq!(full_plan.bytes() - unseen_plan.bytes(), 1024 * 1024 * 4 - 4, "a 1x1 placeholder stays bound");

    // ...and the picture is the one of the scene with shadow casting removed altogether.
    let mut removed = no_receivers(shadow_scene());
    removed.objects.iter_mut().for_each(|o| o.casts_shadow = false);
    assert_eq!(plan(&removed, &r), unseen_plan);
    let a = renderer(unseen, "solutions").render(&r).unwrap();
    let b = renderer(removed, "solutions").render(&r).unwrap();
    assert_eq!(a.image.pixels, b.image.pixels);
    assert!(!a.passes.iter().any(|p| matches!(p, Pass::ShadowMap { .. })));
}

#[test]
fn the_shadow_map_is_drawn_again_only_when_the_light_a_caster_or_the_shadow_pass_changes() {
    let scene = shadow_scene();
    let mut r = renderer(scene.clone(), "solutions");
    let at = |time: f64, position: [f64; 3]| {
        let mut req = request(&scene, time);
        req.camera = Some(Camera { position, ..scene.camera.clone() });
        req
    };
    let drew = |frame: &shadelab_render::Frame| frame.passes.iter().any(|p| matches!(p, Pass::ShadowMap { .. }));
    assert!(drew(&r.render(&at(1.0, [0.0, 1.0, -10.0])).unwrap()));
    // The camera moves, the light and the spinning figure do not: the map is reused...
    let moved = r.render(&at(1.0, [3.0, 2.0, -9.0])).unwrap();
    assert!(!drew(&moved));
    // ...and the picture is what a fresh renderer draws.
    let fresh = renderer(scene.clone(), "solutions").render(&at(1.0, [3.0, 2.0, -9.0])).unwrap();
    assert_eq!(moved.image.pixels, fresh.image.pixels);
    // Time moves the light (and spins the figure): drawn again.
    assert!(drew(&r.render(&at(1.5, [3.0, 2.0, -9.0])).unwrap()));
    // The same files saved again are not new shaders (nothing is compiled): reused.
    let compiled = r.compilations();
    r.load_shaders(&root().join("solutions")).unwrap();
    assert_eq!(r.compilations(), compiled, "the same text again compiles nothing");
    assert!(!drew(&r.render(&at(1.5, [3.0, 2.0, -9.0])).unwrap()));
    // Changed text the shadow pass does not read (the main pass's file): reused, and the
    // picture is a fresh renderer's with those shaders...
    let set = r.lab().load(&root().join("solutions")).unwrap();
    let edited = |name: &str| {
        let files = set
            .files()
            .iter()
            .map(|f| {
                let text =
                    if f.path.ends_with(name) { format!("{}\n// saved again\n", f.text) } else { f.text.clone() };
                SourceFile::from_bytes(&f.path, text.into_bytes()).unwrap()
            })
            .collect();
        ShaderSet::from_files(&set.root, &set.lab, files)
    };
    r.set_shaders(&edited("shadow.wgsl")).unwrap();
    assert_eq!(r.compilations(), compiled + 1, "changed text is compiled");
    let kept = r.render(&at(1.5, [3.0, 2.0, -9.0])).unwrap();
    assert!(!drew(&kept));
    let mut fresh = renderer(scene.clone(), "solutions");
    fresh.set_shaders(&edited("shadow.wgsl")).unwrap();
    assert_eq!(kept.image.pixels, fresh.render(&at(1.5, [3.0, 2.0, -9.0])).unwrap().image.pixels);
    // ...while changed text in the shadow pass's own file is drawn again.
    r.set_shaders(&edited("light.wgsl")).unwrap();
    assert!(drew(&r.render(&at(1.5, [3.0, 2.0, -9.0])).unwrap()));
}

#[test]
fn passes_a_scene_does_not_use_are_never_built() {
    // The environment lab has no shadow resources; without mipmapped sampling no mip chain.
    let envmap = scene("envmap");
    let mut r = Renderer::new(gpu(), envmap.clone(), &root().join("assets")).unwrap();
    r.load_shaders(&root().join("solutions")).unwrap();
    let frame = r.render(&request(&envmap, 0.0)).unwrap();
    assert_eq!(frame.passes, [Pass::Main { objects: 2 }]);
    assert_eq!(r.sampled_texture().unwrap().mip_level_count(), 1);
    let mut with_mips = request(&envmap, 0.0);
    with_mips.sampling = Some(Sampling { mipmaps: true, anisotropy: 1 });
    r.render(&with_mips).unwrap();
    assert_eq!(
        r.sampled_texture().unwrap().mip_level_count(),
        11,
        "made when first sampled with mipmaps (1024² faces)"
    );
}

#[test]
fn renderers_of_one_device_share_a_texture_while_one_holds_it() {
    let envmap = scene("envmap");
    let mut with_mips = request(&envmap, 0.0);
    with_mips.sampling = Some(Sampling { mipmaps: true, anisotropy: 1 });
    let textures = SharedTextures::new(gpu());
    let assets = root().join("assets");
    let mut a = Renderer::sharing(&textures, envmap.clone(), &assets).unwrap();
    let mut b = Renderer::sharing(&textures, envmap.clone(), &assets).unwrap();
    for r in [&mut a, &mut b] {
        r.load_shaders(&root().join("solutions")).unwrap();
    }
    a.render(&with_mips).unwrap();
    b.render(&request(&envmap, 0.0)).unwrap();
    let shared = a.sampled_texture().unwrap();
    assert_eq!(b.sampled_texture().as_ref(), Some(&shared), "one upload, its mip chain made once for both");
    assert_eq!(shared.mip_level_count(), 11);
    // A renderer on its own device's store uploads its own.
    let mut alone = Renderer::new(gpu(), envmap.clone(), &assets).unwrap();
    alone.load_shaders(&root().join("solutions")).unwrap();
    alone.render(&request(&envmap, 0.0)).unwrap();
    assert_ne!(alone.sampled_texture(), Some(shared));

    // The store keeps no texture that no renderer holds.
    let held = textures.get(&assets, &envmap.texture.as_ref().unwrap().source).unwrap();
    let gone = std::sync::Arc::downgrade(&held);
    drop((a, b, held));
    assert!(gone.upgrade().is_none(), "the texture outlived its renderers");
}

#[test]
fn renderers_kept_are_bounded_and_the_least_recently_used_goes() {
    let made = std::cell::Cell::new(0);
    let make = || {
        made.set(made.get() + 1);
        Ok::<_, shadelab_render::RenderError>(scene("shadow"))
    };
    let mut renderers = Renderers::new(gpu(), root().join("assets")).keeping(2);
    for key in ["a", "b", "a", "c", "a", "b"] {
        renderers.get(key, make).unwrap();
        assert!(renderers.len() <= 2);
    }
    // a, b, (a kept), c drops b, (a kept), b again drops c.
    assert_eq!(made.get(), 4);
}
