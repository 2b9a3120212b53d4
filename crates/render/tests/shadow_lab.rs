//! The shadow-mapping lab rendered on a real device (lavapipe in CI): the reference must show
//! what the lab teaches, the handout must render without shadows.

mod common;

use common::*;
use glam::DVec3;
use shadelab_render::scene::FrameState;
use shadelab_render::{Msaa, Parameter, RenderRequest, Renderer, Scene, View};

const FLOOR_Y: f64 = -1.5;
/// The figure's pelvis, world space (feet at y = -1.5).
const PELVIS: DVec3 = DVec3::new(0.0, 0.5, 0.0);
/// At t = 2 s the light is at 100° of its orbit and throws the shadow across the visible floor.
const T: f64 = 2.0;

/// A floor point inside the pelvis's shadow and one well to the side of the whole shadow, both
/// on screen and inside the light's frustum (so the lit one is lit by the depth compare, not
/// by the outside-the-frustum rule).
fn probe_points(state: &FrameState) -> ((u32, u32), (u32, u32)) {
    let shadow = shadow_on_floor(state, PELVIS, FLOOR_Y);
    let along = (shadow - DVec3::new(0.0, FLOOR_Y, 0.0)).normalize();
    let side = DVec3::Y.cross(along).normalize();
    let lit = shadow + side * 1.6;
    let vp = light_view_projection(state);
    for (name, p) in [("shadow", shadow), ("lit", lit)] {
        assert!(to_texel(vp, p, 1024).is_some(), "{name} probe {p} outside the light frustum");
    }
    let px = |p| to_pixel(state, p, WIDTH, HEIGHT).unwrap_or_else(|| panic!("probe {p} off screen"));
    (px(shadow), px(lit))
}

#[test]
fn reference_darkens_the_floor_in_the_figure_shadow_only() {
    let scene = shadow_scene();
    let state = FrameState::at(&scene, T, f64::from(WIDTH) / f64::from(HEIGHT)).unwrap();
    let (in_shadow, lit) = probe_points(&state);
    let mut r = renderer(scene.clone(), "solutions");

    let frame = r.render(&request(&scene, T)).unwrap();
    let dark = luminance(frame.image.pixel(in_shadow.0, in_shadow.1));
    let bright = luminance(frame.image.pixel(lit.0, lit.1));
    // Floor: ambient 0.2 * 0.2 = 0.04 in shadow; + diffuse 0.8 * 0.1 * cos when lit.
    assert!((dark - 0.04).abs() < 0.01, "shadowed floor should be ambient only, got {dark}");
    assert!(bright > dark + 0.04, "lit floor {bright} must be clearly brighter than shadow {dark}");

    let mut term_request = request(&scene, T);
    term_request.view = View::ShadowTerm;
    let term = r.render(&term_request).unwrap();
    assert_eq!(term.image.pixel(in_shadow.0, in_shadow.1)[0], 0.0);
    assert_eq!(term.image.pixel(lit.0, lit.1)[0], 1.0);
}

#[test]
fn handout_renders_without_shadows() {
    let scene = shadow_scene();
    let state = FrameState::at(&scene, T, f64::from(WIDTH) / f64::from(HEIGHT)).unwrap();
    let (in_shadow, lit) = probe_points(&state);
    let mut r = renderer(scene.clone(), "shaders");
    let frame = r.render(&request(&scene, T)).unwrap();
    assert_eq!(frame.image.non_finite_count(), 0);
    let a = luminance(frame.image.pixel(in_shadow.0, in_shadow.1));
    let b = luminance(frame.image.pixel(lit.0, lit.1));
    assert!(a > 0.08 && b > 0.08, "handout floor is lit everywhere: {a} {b}");

    // The figure is drawn (the handout is wrong, not broken): its pixels differ from the clear colour.
    let centre = frame.image.pixel(WIDTH / 2, HEIGHT / 2);
    assert!((luminance(centre) - 0.9).abs() > 0.1, "figure missing from the handout render: {centre:?}");
}

#[test]
fn depth_map_nearest_texel_lies_on_the_figure() {
    let scene = shadow_scene();
    let state = FrameState::at(&scene, T, 1.0).unwrap();
    let mut r = renderer(scene.clone(), "solutions");
    let mut req = request(&scene, T);
    req.read_shadow_map = true;
    let map = r.render(&req).unwrap().shadow_map.expect("the shadow lab has a depth map");

    let (index, &nearest) = map.values.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).unwrap();
    assert!(nearest < 1.0, "depth map is empty");
    let covered = map.values.iter().filter(|&&d| d < 1.0).count();
    assert!(covered > 5_000, "figure covers only {covered} texels");

    // Unproject the nearest texel back to the world: it must be on the figure (within its
    // bounding cylinder), and no nearer to the light than the figure allows.
    let (x, y) = ((index as u32 % map.size) as f64 + 0.5, (index as u32 / map.size) as f64 + 0.5);
    let ndc = DVec3::new(x / map.size as f64 * 2.0 - 1.0, 1.0 - y / map.size as f64 * 2.0, nearest as f64);
    let world = light_view_projection(&state).inverse().project_point3(ndc);
    let radial = (world.x * world.x + world.z * world.z).sqrt();
    assert!(
        radial < 1.0 && (FLOOR_Y..FLOOR_Y + 3.95).contains(&world.y),
        "nearest texel at {world}, not on the figure"
    );

    // The handout's identity light view sees nothing of the figure.
    let mut handout = renderer(scene, "shaders");
    let empty = handout.render(&req).unwrap().shadow_map.unwrap();
    assert!(empty.values.iter().all(|&d| d == 1.0));
}

/// Pixels where the figure (or the light marker) is drawn: the scene rendered without its
/// floor, compared with the clear colour.
fn figure_mask(scene: &shadelab_render::Scene, time: f64) -> Vec<bool> {
    let mut no_floor = scene.clone();
    no_floor.objects.retain(|o| o.name != "floor");
    let mut r = renderer(no_floor.clone(), "solutions");
    let mut req = request(&no_floor, time);
    req.msaa = Msaa::Off;
    let image = r.render(&req).unwrap().image;
    image.pixels.iter().map(|p| (0..3).any(|c| (p[c] - 0.9).abs() > 1e-3)).collect()
}

/// On the floor, a receiver facing the light, PCF's greys sit within a few pixels of the hard
/// shadow's edge and everything else is unchanged. (On the figure's own terminator the light
/// grazes the surface, one shadow-map texel spans many pixels and PCF legitimately spreads
/// wider, so the figure is masked out.)
#[test]
fn pcf_softens_the_floor_shadow_edge_and_nothing_else() {
    let scene = shadow_scene();
    let figure = figure_mask(&scene, T);
    let mut r = renderer(scene.clone(), "solutions");
    let mut req = request(&scene, T);
    req.view = View::ShadowTerm;
    req.msaa = Msaa::Off; // MSAA would blend geometric edges too
    req.pcf = Some(false);
    let hard = r.render(&req).unwrap().image;
    req.pcf = Some(true);
    let soft = r.render(&req).unwrap().image;

    // The clear colour, and the shadow-term view's colour for surfaces facing away.
    let background = |v: f32| (v - 0.9).abs() < 1e-3 || v == 0.25;
    assert!(hard.pixels.iter().all(|p| p[0] == 0.0 || p[0] == 1.0 || background(p[0])), "hard shadows are 0 or 1");
    let within = |x: u32, y: u32, r: i64, f: &dyn Fn(u32, u32) -> bool| {
        (-r..=r).any(|dy| {
            (-r..=r).any(|dx| {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                (0..WIDTH as i64).contains(&nx) && (0..HEIGHT as i64).contains(&ny) && f(nx as u32, ny as u32)
            })
        })
    };
    let on_figure = |x: u32, y: u32| figure[(y * WIDTH + x) as usize];
    let mut intermediate = 0;
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let (s, h) = (soft.pixel(x, y)[0], hard.pixel(x, y)[0]);
            if background(h) || within(x, y, 1, &on_figure) {
                continue;
            }
            let near_edge = within(x, y, 3, &|nx, ny| hard.pixel(nx, ny)[0] != h && !background(hard.pixel(nx, ny)[0]));
            if s > 0.0 && s < 1.0 {
                intermediate += 1;
                assert!(near_edge, "PCF grey {s} at ({x}, {y}) far from any shadow edge");
            } else if !near_edge {
                assert_eq!(s, h, "PCF changed ({x}, {y}) away from every edge");
            }
        }
    }
    assert!(intermediate > 100, "PCF produced only {intermediate} intermediate floor pixels");
}

#[test]
fn float_readback_has_no_nan_or_inf() {
    let scene = shadow_scene();
    for shaders in ["solutions", "shaders"] {
        let mut r = renderer(scene.clone(), shaders);
        for (time, msaa, view, pcf) in [
            (0.0, Msaa::X4, View::Final, false),
            (1.5, Msaa::Off, View::Final, true),
            (3.6, Msaa::X4, View::ShadowTerm, true),
            (5.0, Msaa::Off, View::DepthMap, false),
        ] {
            let mut req = request(&scene, time);
            (req.msaa, req.view, req.pcf) = (msaa, view, Some(pcf));
            let frame = r.render(&req).unwrap();
            assert_eq!(frame.image.non_finite_count(), 0, "{shaders} t={time} {view:?}");
        }
    }
}

#[test]
fn msaa_changes_only_edge_pixels() {
    let scene = shadow_scene();
    let mut r = renderer(scene.clone(), "solutions");
    let mut req = request(&scene, T);
    req.msaa = Msaa::Off;
    let aliased = r.render(&req).unwrap().image;
    req.msaa = Msaa::X4;
    let smooth = r.render(&req).unwrap().image;
    let differs = |x: u32, y: u32| {
        let (a, b) = (aliased.pixel(x, y), smooth.pixel(x, y));
        (0..3).any(|c| (a[c] - b[c]).abs() > 0.02)
    };
    let mut changed = 0;
    for y in 1..HEIGHT - 1 {
        for x in 1..WIDTH - 1 {
            if differs(x, y) {
                changed += 1;
                // An edge of the aliased image: some neighbour differs from this pixel there.
                let c = aliased.pixel(x, y);
                let edge = [(0i32, 1i32), (1, 0), (0, -1), (-1, 0)].iter().any(|(dx, dy)| {
                    let n = aliased.pixel((x as i32 + dx) as u32, (y as i32 + dy) as u32);
                    (0..3).any(|k| (n[k] - c[k]).abs() > 0.02)
                });
                assert!(edge, "MSAA changed the interior pixel ({x}, {y})");
            }
        }
    }
    assert!(changed > 200, "4x MSAA changed only {changed} pixels");
}

#[test]
fn light_straight_above_gives_finite_matrices_and_a_depth_map() {
    let mut scene = shadow_scene();
    let light = scene.light.as_mut().unwrap();
    light.position = [0.0, 8.0, 0.0];
    light.orbit_deg_per_s = 0.0;
    let state = FrameState::at(&scene, 0.0, 1.0).expect("host matrices stay finite");
    let mut r = renderer(scene.clone(), "solutions");
    let mut req = request(&scene, 0.0);
    req.read_shadow_map = true;
    let frame = r.render(&req).unwrap();
    assert_eq!(frame.image.non_finite_count(), 0);
    let map = frame.shadow_map.unwrap();
    assert!(map.values.iter().all(|d| d.is_finite()));
    let (index, &nearest) = map.values.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).unwrap();
    assert!(nearest < 1.0, "the reference's degenerate look-at must still see the figure");
    // Seen from straight above, the nearest point is the top of the head.
    let (x, y) = ((index as u32 % map.size) as f64 + 0.5, (index as u32 / map.size) as f64 + 0.5);
    let ndc = DVec3::new(x / map.size as f64 * 2.0 - 1.0, 1.0 - y / map.size as f64 * 2.0, nearest as f64);
    let world = light_view_projection(&state).inverse().project_point3(ndc);
    assert!(world.y > 2.0, "nearest texel at {world}, expected the head (y up to 2.4)");
}

#[test]
fn a_broken_shader_keeps_the_last_good_one_rendering() {
    let scene = shadow_scene();
    let mut r = renderer(scene.clone(), "solutions");
    let before = r.render(&request(&scene, T)).unwrap().image;

    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path();
    copy_lab(&root().join("solutions"), dir);
    let main = dir.join("shadow/shadow.wgsl");
    let text = std::fs::read_to_string(&main)
        .unwrap()
        .replace("return eye_to_light * eye_position;", "return eye_to_light * ;");
    std::fs::write(&main, text).unwrap();
    let errors = r.load_shaders(dir).unwrap_err();
    assert!(errors[0].path.ends_with("shadow/shadow.wgsl"), "{errors:?}");

    let after = r.render(&request(&scene, T)).unwrap().image;
    assert_eq!(before.pixels, after.pixels, "the last good shaders must keep rendering");
}

fn copy_lab(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to.join("shadow")).unwrap();
    for name in ["light.wgsl", "shadow.wgsl"] {
        std::fs::copy(from.join("shadow").join(name), to.join("shadow").join(name)).unwrap();
    }
}

#[test]
fn a_receiver_that_opts_out_is_never_shadowed() {
    let mut scene = shadow_scene();
    let state = FrameState::at(&scene, T, f64::from(WIDTH) / f64::from(HEIGHT)).unwrap();
    let (in_shadow, _) = probe_points(&state);
    scene.objects.iter_mut().find(|o| o.name == "floor").unwrap().receives_shadow = false;
    let mut r = renderer(scene.clone(), "solutions");
    let mut req = request(&scene, T);
    req.view = View::ShadowTerm;
    let term = r.render(&req).unwrap();
    assert_eq!(term.image.pixel(in_shadow.0, in_shadow.1)[0], 1.0);
}

/// Every vertex of the figure, projected with the host's light camera, lands on a texel whose
/// stored depth is no farther than the vertex (it is either the visible surface or behind
/// it). A light view that is mirrored, rotated or looks elsewhere puts vertices on background.
#[test]
fn depth_map_agrees_with_the_host_light_camera() {
    let scene = shadow_scene();
    let state = FrameState::at(&scene, T, 1.0).unwrap();
    let mut r = renderer(scene.clone(), "solutions");
    let mut req = request(&scene, T);
    req.read_shadow_map = true;
    let map = r.render(&req).unwrap().shadow_map.unwrap();

    let figure = shadelab_render::mesh::MeshData::load(&root().join("assets"), "figure.obj").unwrap();
    let model = state.objects.iter().find(|o| o.mesh == "figure.obj").unwrap().model;
    let vp = light_view_projection(&state);
    let mut checked = 0;
    for v in figure.vertices.iter().step_by(7) {
        let world = model.transform_point3(DVec3::from(v.position.map(f64::from)));
        let clip = vp * world.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        if ndc.x.abs() >= 1.0 || ndc.y.abs() >= 1.0 {
            continue; // the lab's 30° light frustum cuts off the top of the head
        }
        let (x, y) = (((ndc.x * 0.5 + 0.5) * map.size as f64) as i64, ((0.5 - ndc.y * 0.5) * map.size as f64) as i64);
        // The nearest stored depth around the texel: a silhouette vertex may sit just off the
        // texels rasterisation covered.
        let stored = (-1..=1)
            .flat_map(|dy| (-1..=1).map(move |dx| (x + dx, y + dy)))
            .filter(|(x, y)| (0..map.size as i64).contains(x) && (0..map.size as i64).contains(y))
            .map(|(x, y)| map.at(x as u32, y as u32))
            .fold(f32::INFINITY, f32::min);
        assert!(stored <= ndc.z as f32 + 1e-5, "vertex {world} at depth {} but the map holds {stored}", ndc.z);
        checked += 1;
    }
    assert!(checked > 500);
}

/// A viewport must be 1 to the device's largest texture side in each direction: 0 and one past
/// the limit are refused with an error that says so, 1 x 1 and the limit's neighbours render.
#[test]
fn viewports_are_refused_exactly_outside_what_the_device_can_draw() {
    let scene = shadow_scene();
    let mut r = renderer(scene.clone(), "solutions");
    let max = gpu().device.limits().max_texture_dimension_2d;
    for (width, height) in [(0, 300), (400, 0), (0, 0), (max + 1, 1), (1, max + 1)] {
        let mut req = shadelab_render::RenderRequest::new(&scene, width, height, 1.0);
        req.msaa = shadelab_render::Msaa::Off;
        match r.render(&req) {
            Err(shadelab_render::RenderError::Viewport { width: w, height: h, max: m }) => {
                assert_eq!((w, h, m), (width, height, max));
            }
            other => panic!("{width}x{height}: {:?}", other.map(|f| f.image.width)),
        }
    }
    for (width, height) in [(1, 1), (1, 2), (max, 1)] {
        let mut req = shadelab_render::RenderRequest::new(&scene, width, height, 1.0);
        req.msaa = shadelab_render::Msaa::Off;
        let frame = r.render(&req).unwrap_or_else(|e| panic!("{width}x{height}: {e}"));
        assert_eq!((frame.image.width, frame.image.height), (width, height));
        assert_eq!(frame.image.non_finite_count(), 0);
    }
}

/// The page's readback: pictures drawn one after another into the renderer's one target are
/// each read back as drawn, without waiting at the draw, and match the waiting readback.
#[test]
fn pictures_read_back_later_are_the_ones_drawn_then() {
    let scene = shadow_scene();
    let mut renderer = renderer(scene.clone(), "solutions");
    let times = [0.5, 2.0, 4.0];
    let pending: Vec<_> = times.iter().map(|&t| renderer.render_later(&request(&scene, t)).unwrap()).collect();
    let waited: Vec<_> = times.iter().map(|&t| renderer.render(&request(&scene, t)).unwrap().image).collect();
    for (later, now) in pending.into_iter().zip(&waited) {
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
        while !later.is_ready(gpu()) {
            assert!(std::time::Instant::now() < deadline, "the copy never arrived");
            std::thread::yield_now();
        }
        let later = later.take().unwrap();
        assert_eq!((later.width, later.height), (WIDTH, HEIGHT));
        assert!(later.pixels == now.pixels, "a picture read back later is not the one drawn then");
    }
    assert!(waited[0].pixels != waited[1].pixels, "the light moved, so the pictures differ");
}

/// The grader and the tests read back from several threads sharing one device: a thread
/// whose wait finds the device idle must still get its copy, even when another thread's poll
/// saw the copy finish and has not yet handed it over.
#[test]
fn readbacks_from_threads_sharing_a_device_each_get_their_bytes() {
    use shadelab_render::wgpu::util::DeviceExt as _;
    let threads: Vec<_> = (0..8u8)
        .map(|t| {
            std::thread::spawn(move || {
                for round in 0..40u8 {
                    let bytes: Vec<u8> = (0..256u32).map(|i| (i as u8) ^ t ^ round).collect();
                    let source = gpu().device.create_buffer_init(&shadelab_render::wgpu::util::BufferInitDescriptor {
                        label: Some("source"),
                        contents: &bytes,
                        usage: shadelab_render::wgpu::BufferUsages::COPY_SRC,
                    });
                    let read = shadelab_render::target::read_buffer(gpu(), &source)
                        .unwrap_or_else(|e| panic!("thread {t}, round {round}: {e}"));
                    assert_eq!(read, bytes, "thread {t}, round {round}");
                }
            })
        })
        .collect();
    for thread in threads {
        thread.join().unwrap();
    }
}

/// A request's parameters draw what the scene with those values draws, on the same renderer
/// that drew the scene's own values a moment before (the map remade at its new size, the
/// shadow pass run again for the moved light).
#[test]
fn a_requests_parameters_draw_what_the_scene_with_them_draws() {
    let scene = shadow_scene();
    let mut tuned = renderer(scene.clone(), "solutions");
    let at = |scene: &Scene| RenderRequest { view: View::ShadowTerm, ..request(scene, 2.0) };
    let own = tuned.render(&at(&scene)).unwrap().image;
    for (parameter, value) in [
        (Parameter::ShadowBias, 2e-5),
        (Parameter::ShadowMapSize, 256.0),
        (Parameter::LightHeight, 9.0),
        (Parameter::LightOrbit, -40.0),
    ] {
        let mut request = at(&scene);
        request.tuning.set(parameter, value);
        assert_eq!(tuned.plan(&request).shadow_map_size() == Some(256), parameter == Parameter::ShadowMapSize);
        let picture = tuned.render(&request).unwrap().image;
        let expected_scene = parameter.apply(&scene, value).unwrap();
        let expected = renderer(expected_scene.clone(), "solutions").render(&at(&expected_scene)).unwrap().image;
        assert!(picture.pixels == expected.pixels, "{parameter:?} = {value} draws as the scene with it");
        assert!(picture.pixels != own.pixels, "{parameter:?} = {value} changes the shadow term");
    }
    assert!(tuned.render(&at(&scene)).unwrap().image.pixels == own.pixels, "and without them, the scene's own again");
}

/// The shadow filter: each kernel draws the shadow term its taps make. Hard compare gives 0 or
/// 1 alone; 3x3, 5x5 and Poisson 16 averages of 9, 25 and 16 compares (each value a multiple of
/// 1/9, 1/25, 1/16, some between 0 and 1, and not the other kernels'); the 2x2 hardware kernel
/// a bilinear blend, which is none of those.
#[test]
fn each_shadow_filter_draws_the_averages_its_taps_make() {
    // A green sky, which no shadow term's grey is.
    let scene = Scene { clear_color: [0.0, 1.0, 0.0], ..shadow_scene() };
    let mut r = renderer(scene.clone(), "solutions");
    let values = |r: &mut Renderer, filter: f64| -> Vec<f32> {
        let mut request = RenderRequest { view: View::ShadowTerm, msaa: Msaa::Off, ..request(&scene, 2.0) };
        request.pcf = Some(filter >= 1.0);
        request.tuning.set(Parameter::ShadowFilter, filter);
        let term = r.render(&request).unwrap().image;
        let dont_care = |p: &[f32; 4]| (p[2] - 1.0).abs() < 0.01 && (p[0] - 0.25).abs() < 0.01;
        let sky = |p: &[f32; 4]| p[1] > 0.99 && p[0] < 0.01;
        term.pixels.iter().filter(|p| !dont_care(p) && !sky(p)).map(|p| p[0]).collect()
    };
    let multiple_of = |v: f32, n: f32| ((v * n) - (v * n).round()).abs() < 0.02;
    let between = |vs: &[f32]| vs.iter().filter(|v| **v > 0.02 && **v < 0.98).count();
    let hard = values(&mut r, 0.0);
    assert!(hard.iter().all(|v| *v == 0.0 || *v == 1.0) && hard.contains(&0.0), "hard compare: 0 or 1");
    for (filter, taps, others) in [(2.0, 9.0, [25.0, 16.0]), (3.0, 25.0, [9.0, 16.0]), (4.0, 16.0, [9.0, 25.0])] {
        let vs = values(&mut r, filter);
        assert!(vs.iter().all(|v| multiple_of(*v, taps)), "filter {filter}: averages of {taps} compares");
        assert!(between(&vs) > 50, "filter {filter}: a penumbra ({} pixels)", between(&vs));
        for n in others {
            assert!(vs.iter().any(|v| !multiple_of(*v, n)), "filter {filter} is not the kernel of {n} taps");
        }
    }
    let blended = values(&mut r, 1.0);
    let of_no_box = blended.iter().filter(|v| [9.0, 16.0, 25.0].iter().all(|n| !multiple_of(**v, *n))).count();
    assert!(of_no_box > 20, "2x2 hardware: a bilinear blend ({of_no_box} pixels no box average gives)");
    assert!(between(&values(&mut r, 2.0)) > 0, "the lab's own 3x3 once more, after the others");
}

/// The page draws both pictures at every frame it shows: a picture the renderer holds already
/// (the same request, the same programs, nothing drawn over it since) is not drawn again, and
/// anything that could change it (another picture, an inspection, which draws into the same
/// target, new code) makes the next ask draw it anew.
#[test]
fn a_picture_held_is_not_drawn_again_and_never_stale() {
    let scene = shadow_scene();
    let mut r = renderer(scene.clone(), "solutions");
    let asked = request(&scene, T);
    let shown = |r: &mut Renderer, what: &str| {
        let frames = r.frames();
        let picture = r.draw(&asked).unwrap_or_else(|e| panic!("{what}: {e}")).clone();
        let pixels = shadelab_render::target::read_colour(gpu(), &picture).unwrap();
        (r.frames() - frames, pixels)
    };
    let (drawn, first) = shown(&mut r, "the first ask");
    assert_eq!(drawn, 1);
    let (drawn, again) = shown(&mut r, "the same ask");
    assert_eq!(drawn, 0, "the picture held is not drawn again");
    assert!(again == first);

    r.render(&request(&scene, T + 2.0)).unwrap();
    let (drawn, after_other) = shown(&mut r, "after another picture");
    assert_eq!(drawn, 1, "another picture was drawn into the target");
    assert!(after_other == first);

    let pixel = [WIDTH / 2, HEIGHT / 2];
    r.inspect(&asked, pixel).unwrap();
    let (drawn, after_inspection) = shown(&mut r, "after an inspection");
    assert_eq!(drawn, 1, "an inspection draws into the target");
    assert!(after_inspection == first);

    r.load_shaders(&root().join("solutions")).unwrap();
    let (drawn, _) = shown(&mut r, "the same code again");
    assert_eq!(drawn, 0, "the same text compiles nothing");
    r.load_shaders(&root().join("shaders")).unwrap();
    let (drawn, handout) = shown(&mut r, "new code");
    assert_eq!(drawn, 1, "new code draws anew");
    assert!(handout != first, "the handout draws no shadow");
}
