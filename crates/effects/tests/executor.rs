//! The executor's answers on a real device: each effect is answered as the session's event,
//! and checks of code since changed are not answered.

use shadelab_effects::Executor;
use shadelab_grade::manifest::load_tasks;
use shadelab_grade::reference::Reference;
use shadelab_render::{ColourTarget, Gpu, Lab, RenderRequest, Scene, workspace_root};
use shadelab_workbench::Event;
use std::path::PathBuf;

fn executor() -> (Executor<PathBuf, PathBuf>, PathBuf) {
    let root = workspace_root();
    let gpu = Gpu::headless().expect("a device (lavapipe)");
    let tasks = load_tasks(&root.join("tasks")).unwrap();
    let pack = Reference::open(&root).unwrap();
    let executor = Executor::new(&gpu, root.join("assets"), tasks, pack, Lab::ALL, ColourTarget::Float).unwrap();
    (executor, root)
}

#[test]
fn each_effect_is_answered_as_the_sessions_event() {
    let (mut executor, root) = executor();
    let lab = Lab::from_name("envmap").unwrap();
    let scene_path = root.join("tasks/scenes/envmap.json");
    let scene = || Scene::load(&scene_path).map_err(|e| e.to_string());
    let request = RenderRequest::new(&scene().unwrap(), 64, 48, 0.5);

    // Before any compile the student's side has nothing to read.
    executor.inspect(scene_path.clone(), scene, &request, [32, 24]);
    let answers = executor.wait();
    assert!(
        matches!(&answers[..], [Event::Inspected { pixel: [32, 24], comparison: Err(e) }] if e.contains("not compiled")),
        "{answers:?}"
    );

    let reference = Reference::open(&root).unwrap().lab(lab).unwrap();
    executor.compile(reference.clone(), scene_path.clone(), scene).unwrap().expect("the reference compiles");
    executor.inspect(scene_path.clone(), scene, &request, [32, 24]);
    let [Event::Inspected { comparison: Ok(_), .. }] = &executor.wait()[..] else { panic!("the pixel's values") };

    executor.check(7, "envmap-3.1", |asked| {
        assert_eq!(asked, lab, "the task's lab is read");
        Ok(reference.clone())
    });
    let answers = executor.wait();
    let [Event::Checked { id: 7, result: Ok(report) }] = &answers[..] else { panic!("{answers:?}") };
    assert_eq!(report.id, "envmap-3.1");
    assert_eq!(report.verdict(), shadelab_grade::report::Verdict::Pass, "the reference passes its own task");

    executor.check(8, "no_such_task", |_| Ok(reference.clone()));
    let answers = executor.poll();
    assert!(matches!(&answers[..], [Event::Checked { id: 8, result: Err(_) }]), "{answers:?}");

    executor.check_lab(&reference).unwrap();
    let answers = executor.wait();
    let [Event::LabChecked(reports)] = &answers[..] else { panic!("{answers:?}") };
    assert!(!reports.is_empty() && reports.iter().all(|r| r.verdict() == shadelab_grade::report::Verdict::Pass));
    assert!(!executor.under_way());
}

#[test]
fn a_compile_drops_the_checks_of_the_code_before() {
    let (mut executor, root) = executor();
    let lab = Lab::from_name("shadow").unwrap();
    let scene_path = root.join("tasks/scenes/shadow.json");
    let scene = || Scene::load(&scene_path).map_err(|e| e.to_string());
    let reference = Reference::open(&root).unwrap().lab(lab).unwrap();
    executor.check_lab(&reference).unwrap();
    executor.check(1, "shadow-1.1", |_| Ok(reference.clone()));
    assert!(executor.under_way());
    executor.compile(reference.clone(), scene_path.clone(), scene).unwrap().unwrap();
    assert!(!executor.under_way(), "nothing of the code before is waited for");
    assert!(executor.wait().is_empty(), "and nothing of it answered");
}

/// An edit is compiled into the scene it is made in; a scene opened before is brought to the
/// last good code when it is next asked for (once, however many edits came between), and draws
/// that code, never the one before; a failed edit changes no scene.
#[test]
fn another_scene_is_brought_to_the_last_good_code_when_asked_for() {
    use shadelab_render::shader::{ShaderSet, SourceFile};
    let (mut executor, root) = executor();
    let lab = Lab::from_name("shadow").unwrap();
    let scene_of = |name: &str| {
        let path = root.join("tasks/scenes").join(name);
        (path.clone(), move || Scene::load(&path).map_err(|e| e.to_string()))
    };
    let (here, here_scene) = scene_of("shadow.json");
    let (there, there_scene) = scene_of("shadow-off-centre.json");
    let request = RenderRequest::new(&there_scene().unwrap(), 64, 48, 0.5);
    let with_text = |set: &ShaderSet, edit: &dyn Fn(&str) -> String| {
        let files =
            set.files().iter().map(|f| std::sync::Arc::new(SourceFile { text: edit(&f.text), ..(**f).clone() }));
        ShaderSet::from_files(&set.root, &set.lab, files.collect())
    };
    let reference = Reference::open(&root).unwrap().lab(lab).unwrap();
    let handout = lab.load(&root.join("shaders")).unwrap();

    executor.compile(handout, here.clone(), &here_scene).unwrap().expect("the handout compiles");
    let [student, _] = executor.pairs().get(there.clone(), &there_scene).unwrap();
    assert_eq!(student.compilations(), 1, "a scene opened later is made with the last good code");
    let handouts = student.render_rgba8(&request).unwrap().0;

    // Two edits in the scene shown: the reference, then the same code with a comment added.
    executor.compile(reference.clone(), here.clone(), &here_scene).unwrap().unwrap();
    let commented = with_text(&reference, &|text| format!("{text}\n// checked\n"));
    executor.compile(commented, here.clone(), &here_scene).unwrap().unwrap();
    let [student, reference_side] = executor.pairs().get(there.clone(), &there_scene).unwrap();
    assert_eq!(student.compilations(), 2, "brought once, to the last code, not at each edit");
    let theirs = reference_side.render_rgba8(&request).unwrap().0;
    let yours = student.render_rgba8(&request).unwrap().0;
    assert!(yours != handouts, "the code before is not what is drawn");
    assert!(yours == theirs, "the reference's code, drawn as the reference draws it");

    let broken = with_text(&reference, &|text| format!("{text}\nfn broken( {{\n"));
    let failed = executor.compile(broken, here.clone(), &here_scene).unwrap();
    assert!(failed.is_err(), "the broken edit fails");
    for (key, scene) in [(&here, &here_scene as &dyn Fn() -> Result<Scene, String>), (&there, &there_scene)] {
        let request = RenderRequest::new(&scene().unwrap(), 64, 48, 0.5);
        let [student, reference_side] = executor.pairs().get(key.clone(), scene).unwrap();
        let compilations = student.compilations();
        let picture = student.render_rgba8(&request).unwrap().0;
        let theirs = reference_side.render_rgba8(&request).unwrap().0;
        assert!(picture == theirs, "{}: the last good code keeps drawing", key.display());
        assert_eq!(compilations, if key == &here { 3 } else { 2 }, "{}: nothing compiled", key.display());
    }
}

/// The workbench's measurement of a picture is the sweep's for the same settings: on the
/// sweep's scene, size and light position, with the lab's bias and with one far below it.
#[test]
fn a_measurement_gives_the_sweeps_figures_for_the_same_settings() {
    use shadelab_render::{Msaa, Parameter};
    use shadelab_sweep::shadow::{self, Config, Filter};
    let (mut executor, root) = executor();
    let lab = Lab::from_name("shadow").unwrap();
    let scene_path = root.join("tasks/scenes/shadow.json");
    let scene = || Scene::load(&scene_path).map_err(|e| e.to_string());
    let reference = Reference::open(&root).unwrap().lab(lab).unwrap();
    executor.compile(reference, scene_path.clone(), scene).unwrap().unwrap();
    let (width, height) = shadow::PICTURE;
    let time = 2.0;
    for bias in [0.001, 2e-5] {
        let mut request = RenderRequest::new(&scene().unwrap(), width, height, time);
        (request.msaa, request.pcf) = (Msaa::Off, Some(false));
        request.tuning.set(Parameter::ShadowBias, bias);
        let pictures = executor.to_measure(scene_path.clone(), scene, &request).unwrap();
        let measured = pictures.measure(&root.join("assets")).unwrap();
        let sides = measured.shadow().expect("the shadow lab is measured against visibility");
        let config = Config { map_size: 1024, filter: Filter::Hard, bias };
        let rows = shadow::sweep(executor.gpu(), &root, &[config], &[time], |_| {}).unwrap();
        let row = &rows[0];
        for side in sides {
            assert_eq!((side.pixels, side.acne, side.missing), (row.pixels, row.false_shadow, row.missing_shadow));
            assert!((side.rmse - row.visibility_rmse).abs() < 1e-12, "{} against {}", side.rmse, row.visibility_rmse);
        }
        let marked = measured.marks.pixels().filter(|p| p[3] > 0).count();
        assert_eq!(marked, row.false_shadow + row.missing_shadow, "every wrong pixel marked, no other");
        // Without waiting, as the page measures, the rays cast a share at each poll: the same
        // figures and marks, the frames timed by the GPU's timestamps (lavapipe has them).
        executor.measure_later(3, scene_path.clone(), scene, &request);
        let mut answers = Vec::new();
        let mut polls = 0;
        while answers.is_empty() {
            answers = executor.poll();
            polls += 1;
        }
        let [Event::Measured { frame: 3, result: Ok(later) }] = &answers[..] else { panic!("{answers:?}") };
        assert_eq!(later.errors, measured.errors);
        assert!(
            later.frame_ms.is_some_and(|ms| ms.iter().all(|t| *t > 0.0)),
            "timed by timestamps: {:?}",
            later.frame_ms
        );
        assert_eq!(later.marks, measured.marks, "the same marks");
        assert!(polls > 2, "the rays are cast over several polls ({polls})");
        println!("bias {bias}: {row:?}");
    }
}

/// The workbench's measurement of an environment-lab picture is the cube-map sweep's for the
/// same settings: on the sweep's scene and size, at the lab's face size and at the smallest.
#[test]
fn a_cube_map_measurement_gives_the_sweeps_figures_for_the_same_settings() {
    use shadelab_sweep::cubemap;
    let (mut executor, root) = executor();
    let lab = Lab::from_name("envmap").unwrap();
    let scene_path = root.join("tasks/scenes/envmap.json");
    let scene = || Scene::load(&scene_path).map_err(|e| e.to_string());
    let reference = Reference::open(&root).unwrap().lab(lab).unwrap();
    executor.compile(reference, scene_path.clone(), scene).unwrap().unwrap();
    let sizes = [64, 1024];
    let rows = cubemap::sweep(executor.gpu(), &root, &sizes).unwrap();
    for (size, row) in sizes.into_iter().zip(&rows) {
        let request = cubemap::request(&scene().unwrap(), size);
        let measured = executor.to_measure(scene_path.clone(), scene, &request).unwrap().measure(&root.join("assets"));
        let measured = measured.unwrap();
        assert!(measured.shadow().is_none(), "against the supersampled picture");
        for rmse in measured.rmse() {
            assert!((rmse - row.rmse).abs() < 1e-12, "{size}²: {rmse} against the sweep's {}", row.rmse);
        }
        println!("{size}²: {row:?}");
        // Without waiting, as the page measures: the same figures, the frames timed by timestamps.
        executor.measure_later(9, scene_path.clone(), scene, &request);
        let answers = executor.wait();
        let [Event::Measured { frame: 9, result: Ok(later) }] = &answers[..] else { panic!("{answers:?}") };
        assert_eq!(later.rmse(), measured.rmse());
        assert!(
            later.frame_ms.is_some_and(|ms| ms.iter().all(|t| *t > 0.0)),
            "timed by timestamps: {:?}",
            later.frame_ms
        );
        assert_eq!(later.marks, measured.marks, "the same marks");
    }

    assert!(rows[0].rmse > 2.0 * rows[1].rmse, "64² faces are far blurrier than 1024²: {rows:?}");
}

/// A normal-mapping picture is measured against its supersampled picture too: both sides
/// alike with the reference's code, a small error that the map's smallest level (drawn as a
/// 64² map) raises.
#[test]
fn a_normal_map_picture_is_measured_against_its_supersampled_picture() {
    use shadelab_render::{Msaa, Parameter};
    let (mut executor, root) = executor();
    let lab = Lab::from_name("normalmap").unwrap();
    let scene_path = root.join("tasks/scenes/normalmap.json");
    let scene = || Scene::load(&scene_path).map_err(|e| e.to_string());
    let reference = Reference::open(&root).unwrap().lab(lab).unwrap();
    executor.compile(reference, scene_path.clone(), scene).unwrap().unwrap();
    let mut errors = Vec::new();
    for size in [None, Some(64.0)] {
        let mut request = RenderRequest::new(&scene().unwrap(), 160, 120, 1.0);
        request.msaa = Msaa::Off;
        if let Some(size) = size {
            request.tuning.set(Parameter::TextureSize, size);
        }
        let measured = executor.to_measure(scene_path.clone(), scene, &request).unwrap();
        let measured = measured.measure(&root.join("assets")).unwrap();
        let [yours, reference] = measured.rmse();
        assert_eq!(yours, reference, "the same code on both sides");
        assert!(measured.shadow().is_none() && yours.is_finite() && yours > 0.0, "{yours}");
        assert_eq!(measured.marks.dimensions(), (160, 120));
        errors.push(yours);
    }
    assert!(errors[1] > errors[0], "a 64² map: RMSE {} against the scene's map's {}", errors[1], errors[0]);
}
