//! The workbench driven as a student would, headless through egui_kittest's wgpu renderer on
//! lavapipe: tasks, compare modes, the lab's keys, a broken save, "open" in the editor, and
//! its fix.
//!
//! The binary has its own `main` (libtest-mimic's harness, which reads libtest's arguments):
//! the window's snapshot was made on llvmpipe and its tolerance measured there, so on another
//! rasterizer, which antialiases text and edges otherwise, the harness reports that trial as
//! ignored, with the reason; it compares the window the checkout's session ends with, which
//! that session hands over rather than the snapshot trial running a session of its own. And
//! `main` sets `VISUAL` and `EDITOR` to scripts that record their arguments before any thread
//! starts, which a test function could not do soundly.

mod common;

use common::{copy_dir, step_until, workbench, workbench_in};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DVec3;
use libtest_mimic::{Arguments, Failed, Trial};
use shadelab::{CompareMode, Event, ShaderStatus, TaskStatus, Workbench};
use shadelab_render::{View, workspace_root};
use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The watchdog of these sessions. The watchdog has its own test (watchdog.rs); here a loaded
/// machine, whose first frame of the 1024² sky in a debug build can outlast the workbench's
/// 5 s, must not trip it and leave a paused picture in the snapshot.
const PATIENT: Duration = Duration::from_secs(60);

const SESSION: &str = "a_student_session";
const SNAPSHOT: &str = "the_student_sessions_window_matches_its_snapshot";

fn main() -> std::process::ExitCode {
    let args = Arguments::from_args();
    let editors = Editors::install();
    let adapter =
        shadelab_render::Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)").summary();
    if !args.list {
        println!("adapter: {adapter}");
    }
    let llvmpipe = adapter.is_llvmpipe();
    if !llvmpipe && !args.list {
        eprintln!("{SNAPSHOT}: ignored: the snapshot and its tolerance are llvmpipe's, not {adapter}'s");
    }
    // Whether a trial of this name runs under these arguments.
    let runs = |name: &str, ignored: bool| {
        let trial = Trial::test(name, || Ok(())).with_ignored_flag(ignored);
        !args.is_filtered_out(&trial) && !args.is_ignored(&trial)
    };
    let (compare, session_runs) = (runs(SNAPSHOT, !llvmpipe), runs(SESSION, false));
    // The checkout's session hands its last window to the snapshot's trial; when the session is
    // filtered out, that trial runs the session itself.
    let (window, windows) = mpsc::channel();
    let session_window = (compare && session_runs).then(|| window.clone());
    let snapshot_editors = editors.dir.path().to_owned();
    let session_editors = snapshot_editors.clone();
    let trials = vec![
        Trial::test(SESSION, move || {
            student_session(Session::Checkout(&session_editors), session_window);
            Ok(())
        }),
        trial("a_student_session_in_a_bundle", a_student_session_in_a_bundle),
        trial("the_normal_mapping_lab_in_the_workbench", the_normal_mapping_lab_in_the_workbench),
        trial("the_pixel_inspector_the_lab_keys_and_the_jump_to_a_failing_view", the_inspector_keys_and_jump),
        trial("the_parameters_panel_draws_both_pictures_with_its_values", the_parameters_panel),
        trial("the_environment_labs_cube_face_size", the_environment_labs_cube_face_size),
        // Last, so that while it waits for the session's window the other trials have a thread.
        Trial::test(SNAPSHOT, move || {
            // Its own sender goes, so that a session that fails ends the wait.
            if session_runs {
                drop(window);
            } else {
                student_session(Session::Checkout(&snapshot_editors), Some(window));
            }
            let image = windows.recv().map_err(|_| Failed::from("the session ended before its last window"))?;
            egui_kittest::try_image_snapshot_options(
                &image,
                "envmap_side_by_side",
                &egui_kittest::SnapshotOptions::new().threshold(1.5).max_failed_pixels(2000),
            )
            .map_err(Failed::from)
        })
        .with_ignored_flag(!llvmpipe),
    ];
    let conclusion = libtest_mimic::run(&args, trials);
    drop(editors);
    conclusion.exit_code()
}

fn trial(name: &str, test: fn()) -> Trial {
    Trial::test(name, move || {
        test();
        Ok(())
    })
}

/// Scripts standing in for the student's editors, set as `VISUAL` and `EDITOR`: each writes
/// the arguments it was started with, one a line, to `<name>.args` beside itself.
struct Editors {
    dir: tempfile::TempDir,
}

impl Editors {
    const NAMES: [&str; 2] = ["visual", "editor"];

    fn install() -> Self {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        for (name, var) in Self::NAMES.into_iter().zip(["VISUAL", "EDITOR"]) {
            let script = dir.path().join(name);
            // Written whole, then renamed, so a reader never sees half of it.
            std::fs::write(&script, "#!/bin/sh\nprintf '%s\\n' \"$@\" > \"$0.part\" && mv \"$0.part\" \"$0.args\"\n")
                .unwrap();
            std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755)).unwrap();
            // SAFETY: `main` calls this first, before any thread of the process starts (no
            // device, no trial yet), so nothing reads the environment meanwhile.
            unsafe { std::env::set_var(var, &script) };
        }
        Self { dir }
    }

    /// The arguments `name`'s script was started with, once it wrote them.
    fn arguments(dir: &Path, name: &str) -> Option<Vec<String>> {
        let text = std::fs::read_to_string(dir.join(format!("{name}.args"))).ok()?;
        Some(text.lines().map(str::to_owned).collect())
    }
}

/// Where a student session runs.
#[derive(Clone, Copy)]
enum Session<'a> {
    /// In the checkout, with the fake editors' folder: its window is the snapshot's (the
    /// checkout's instructions list hidden views a bundle's do not).
    Checkout(&'a Path),
    /// In a student bundle.
    Bundle(&'a Path),
}

/// The same session in the bundle a course hands out, which has no solutions/ and no
/// mutation files: the reference comes from its pack, and Check still grades.
fn a_student_session_in_a_bundle() {
    let scratch = tempfile::tempdir().unwrap();
    let bundle = scratch.path().join("bundle");
    shadelab_grade::bundle::write(&workspace_root(), &bundle).unwrap();
    assert!(!bundle.join("solutions").exists() && !bundle.join("tasks/mutations").exists());
    student_session(Session::Bundle(&bundle), None);
}

/// `window`: where to send the window at the end, for the snapshot's trial.
fn student_session(session: Session<'_>, window: Option<mpsc::Sender<image::RgbaImage>>) {
    let root = match session {
        Session::Checkout(_) => workspace_root(),
        Session::Bundle(bundle) => bundle.to_owned(),
    };
    let scratch = tempfile::tempdir().unwrap();
    let shaders = scratch.path().join("shaders");
    copy_dir(&root.join("shaders"), &shaders);
    let mut harness = workbench_in(root, shaders.clone(), "shadow-2.4", PATIENT);

    step_until(&mut harness, "the first frame", |a| {
        a.frame_id().is_some() && matches!(a.session().shaders(), ShaderStatus::Good { .. })
    });
    // The task panel's live status: the handout fails every shadow task's public views.
    let shadow_tasks = |a: &Workbench| {
        a.session()
            .tasks()
            .iter()
            .filter(|t| t.lab().name() == "shadow")
            .map(|t| a.session().live(&t.task.id))
            .collect::<Vec<_>>()
    };
    step_until(&mut harness, "the task statuses", |a| shadow_tasks(a).iter().all(|s| *s == Some(TaskStatus::Failing)));
    assert_eq!(harness.state().task().task.id, "shadow-2.4");

    // Compare modes from the toolbar.
    for (label, mode) in [
        ("Difference", CompareMode::Difference),
        ("Wipe", CompareMode::Wipe),
        ("Yours", CompareMode::Student),
        ("Side by side", CompareMode::SideBySide),
    ] {
        harness.get_by_label(label).click();
        harness.step();
        assert_eq!(harness.state().session().compare(), mode);
    }

    // Check: the selected task on its public views, with the known mistake's hint.
    harness.get_by_label("Check this task (public views)").click();
    step_until(&mut harness, "the check", |a| a.session().report().is_some());
    let report = harness.state().session().report().cloned().unwrap().expect("the check runs");
    assert!(!report.passed && report.diagnosis.is_some(), "the handout fails Task 2.4 with a diagnosis");

    // A broken save: the error panel lists it at the right line, the last good picture stays.
    let before = harness.state().student_image().cloned().unwrap();
    let file = shaders.join("shadow/shadow.wgsl");
    let good = std::fs::read_to_string(&file).unwrap();
    let broken = good.replacen("    return 1.0;\n}", "    return 1.0 +;\n}", 1);
    let line = broken.lines().position(|l| l.contains("return 1.0 +;")).unwrap() as u32 + 1;
    std::fs::write(&file, &broken).unwrap();
    step_until(&mut harness, "the diagnostics", |a| matches!(a.session().shaders(), ShaderStatus::Broken(_)));
    let diagnostic = match harness.state().session().shaders() {
        ShaderStatus::Broken(diagnostics) => diagnostics[0].clone(),
        other => panic!("the diagnostics went away: {other:?}"),
    };
    assert_eq!((diagnostic.path.as_path(), diagnostic.line), (file.as_path(), line));
    assert!(harness.query_by_label_contains("showing the last good shader").is_some());
    assert!(shadow_tasks(harness.state()).iter().all(|s| *s == Some(TaskStatus::CompileError)));

    // "open" starts $VISUAL (set, like $EDITOR, to a script that records its arguments) at the
    // error's line; $VISUAL comes first.
    if let Session::Checkout(editors) = session {
        harness.query_all_by_label("open").next().expect("an `open` button beside the error").click();
        harness.step();
        let started = Instant::now();
        let arguments = loop {
            if let Some(arguments) = Editors::arguments(editors, "visual") {
                break arguments;
            }
            assert!(started.elapsed() < Duration::from_secs(20), "$VISUAL was not started");
            std::thread::sleep(Duration::from_millis(20));
        };
        assert_eq!(arguments, [format!("+{line}"), file.display().to_string()], "the file at the error's line");
        assert_eq!(Editors::arguments(editors, "editor"), None, "$VISUAL before $EDITOR");
    }

    let id = harness.state().frame_id();
    harness.state_mut().set_time(2.5); // a new frame still renders, with the last good shader
    step_until(&mut harness, "a frame with the last good shader", |a| a.frame_id() != id);
    // Not the neutral grey the worker shows when no shader ever compiled: the last good one drew it.
    let after = harness.state().student_image().unwrap();
    assert!(after.pixels().any(|p| p.0 != [60, 60, 60, 255]) && !before.pixels().all(|p| p.0 == [60, 60, 60, 255]));

    // The fix clears it.
    std::fs::write(&file, &good).unwrap();
    step_until(&mut harness, "the fix to compile", |a| matches!(a.session().shaders(), ShaderStatus::Good { .. }));
    assert!(harness.query_by_label_contains("showing the last good shader").is_none());
    step_until(&mut harness, "the statuses after the fix", |a| {
        shadow_tasks(a).iter().all(|s| *s == Some(TaskStatus::Failing))
    });

    // Another lab, and its filtering keys.
    harness.get_by_label("envmap-3.3 Task 3.3: the cube-map lookup").click();
    step_until(&mut harness, "the environment lab", |a| a.task().task.id == "envmap-3.3");
    harness.key_press(egui::Key::I);
    harness.step();
    assert_eq!(harness.state().session().switches().sampling.anisotropy, 1, "anisotropy is refused without mipmaps");
    assert!(harness.state().session().notice().is_some_and(|n| n.contains("mipmapping")));
    harness.key_press(egui::Key::M);
    harness.step();
    harness.key_press(egui::Key::I);
    harness.step();
    assert!(
        harness.state().session().switches().sampling.mipmaps
            && harness.state().session().switches().sampling.anisotropy == 16
    );
    let id = harness.state().frame_id();
    step_until(&mut harness, "a frame with mipmaps and anisotropy", |a| a.frame_id() != id && a.frame_id().is_some());
    harness.key_press(egui::Key::M);
    harness.step();
    assert_eq!(
        (
            harness.state().session().switches().sampling.mipmaps,
            harness.state().session().switches().sampling.anisotropy
        ),
        (false, 1),
        "M off takes anisotropy with it"
    );

    // The window as the snapshot shows it: no timings, the statuses in, the final frame.
    harness.state_mut().readouts = false;
    step_until(&mut harness, "the environment lab's statuses", |a| {
        a.session()
            .tasks()
            .iter()
            .filter(|t| t.lab().name() == "envmap")
            .all(|t| a.session().live(&t.task.id) == Some(TaskStatus::Failing))
    });
    harness.state_mut().set_time(0.0);
    step_until(&mut harness, "the final frame", |a: &Workbench| a.session().settled());
    harness.step();
    if let Some(window) = window {
        // The snapshot's trial compares it (UPDATE_SNAPSHOTS=1 remakes the snapshot).
        let _ = window.send(harness.render().expect("the window renders"));
    }
}

/// The normal-mapping lab, which only its description and its data add, in the workbench: its
/// switches, the student's render beside the reference's, the live statuses and a mistake.
fn the_normal_mapping_lab_in_the_workbench() {
    let scratch = tempfile::tempdir().unwrap();
    let shaders = scratch.path().join("shaders");
    copy_dir(&workspace_root().join("solutions"), &shaders);
    let mut harness = workbench(shaders.clone(), "normalmap-4.2", PATIENT);
    step_until(&mut harness, "the first frame", |a| {
        a.frame_id().is_some() && matches!(a.session().shaders(), ShaderStatus::Good { .. })
    });
    assert!(harness.query_by_label("Mipmaps (M)").is_some() && harness.query_by_label("Anisotropic 16x (I)").is_some());
    assert!(harness.query_by_label("PCF (P)").is_none(), "the shadow lab's switches are not this lab's");
    step_until(&mut harness, "the final frame", |a: &Workbench| a.session().settled());
    assert_eq!(harness.state().student_image(), harness.state().reference_image(), "the reference's own code");

    let statuses = |a: &Workbench, want: TaskStatus| {
        a.session().tasks().iter().filter(|t| t.lab().name() == "normalmap").all(|t| {
            let expected = if t.task.id == "normalmap-4.2" { want } else { TaskStatus::Passing };
            a.session().live(&t.task.id) == Some(expected)
        })
    };
    step_until(&mut harness, "every task passing", |a| statuses(a, TaskStatus::Passing));

    harness.key_press(egui::Key::M);
    harness.step();
    assert!(harness.state().session().switches().sampling.mipmaps, "M switches the normal map's mipmaps");
    // The anisotropy level from the parameters panel: both pictures drawn with it.
    step_until(&mut harness, "the mipmapped frame", |a: &Workbench| a.session().settled());
    let mipmapped = harness.state().student_image().cloned();
    harness.get_by_label("Parameters").click();
    harness.run_steps(2);
    harness.get_by_label("4").scroll_to_me();
    harness.run_steps(30);
    harness.get_by_label("4").click();
    harness.run_steps(2);
    assert_eq!(harness.state().session().switches().sampling.anisotropy, 4);
    step_until(&mut harness, "the anisotropic frame", |a: &Workbench| a.session().settled());
    assert_eq!(harness.state().student_image(), harness.state().reference_image(), "both at the same level");
    assert_ne!(harness.state().student_image().cloned(), mipmapped, "anisotropy sharpens the oblique floor");
    // The map's strength: flat at 0, both pictures alike.
    let bumped = harness.state().student_image().cloned();
    let slider = harness.get_by_role_and_label(egui::accesskit::Role::Slider, "normal map strength");
    slider.set_value_accesskit(0.0);
    harness.run_steps(2);
    step_until(&mut harness, "the flat map's frame", |a: &Workbench| a.session().settled());
    assert_eq!(harness.state().student_image(), harness.state().reference_image(), "both at the same strength");
    assert_ne!(harness.state().student_image().cloned(), bumped, "a flat map draws no bumps");
    harness.get_by_label("Reset to the lab's values").click();
    harness.run_steps(2);

    // The green channel read the other way up: Task 4.2 fails, the others still pass.
    let file = shaders.join("normalmap/normalmap.wgsl");
    let good = std::fs::read_to_string(&file).unwrap();
    let flipped = good.replacen(
        "let tangent_space = texel * 2.0 - 1.0;",
        "let tangent_space = (texel * 2.0 - 1.0) * vec3<f32>(1.0, -1.0, 1.0);",
        1,
    );
    assert_ne!(flipped, good);
    std::fs::write(&file, &flipped).unwrap();
    step_until(&mut harness, "Task 4.2 failing", |a| statuses(a, TaskStatus::Failing));
    step_until(&mut harness, "the frame of the mistake", |a: &Workbench| a.session().settled());
    assert_ne!(harness.state().student_image(), harness.state().reference_image());

    // The labs above the task list: a click opens a lab's first task, and its pictures.
    harness.get_by_label("shadow").scroll_to_me();
    harness.run_steps(30);
    harness.get_by_label("shadow").click();
    harness.run_steps(2);
    assert_eq!(harness.state().task().task.id, "shadow-1.1", "the shadow lab's first task");
    step_until(&mut harness, "the shadow lab's frame", |a: &Workbench| {
        a.session().settled() && a.student_image().is_some()
    });
    assert!(harness.query_by_label("PCF (P)").is_some(), "the shadow lab's switches");
}

/// A click is a click however long its press was seen before its release; the environment
/// lab's cube-face size from the parameters panel: 256² draws both pictures alike and blurrier
/// than the lab's 1024², with a larger error against the picture at 16 samples a pixel, and
/// reset brings the lab's picture back.
fn the_environment_labs_cube_face_size() {
    let scratch = tempfile::tempdir().unwrap();
    let shaders = scratch.path().join("shaders");
    copy_dir(&workspace_root().join("solutions"), &shaders);
    let mut harness = workbench(shaders, "envmap-3.3", PATIENT);
    let settled = |harness: &mut Harness<'_, Workbench>, what: &str| {
        step_until(harness, what, |a: &Workbench| a.session().settled() && a.student_image().is_some());
        let (student, reference) = (harness.state().student_image(), harness.state().reference_image());
        assert_eq!(student, reference, "{what}: both pictures drawn at the same size");
        student.cloned().unwrap()
    };
    let own = settled(&mut harness, "the lab's picture");

    // A click whose release is seen seconds after its press (a frame of the page that builds
    // pipelines on WebGL2 takes that long) is a click still: Task 3.1 opens.
    let label = "envmap-3.1 Task 3.1: the camera ray in world space";
    harness.get_by_label(label).scroll_to_me();
    harness.run_steps(30);
    let row = harness.get_by_label(label).rect().center();
    let (button, modifiers) = (egui::PointerButton::Primary, egui::Modifiers::default());
    harness.event(egui::Event::PointerMoved(row));
    harness.event(egui::Event::PointerButton { pos: row, button, pressed: true, modifiers });
    harness.step();
    let pressed_at = harness.ctx.input(|i| i.time);
    harness.input_mut().time = Some(pressed_at + 3.0);
    harness.event(egui::Event::PointerButton { pos: row, button, pressed: false, modifiers });
    harness.step();
    harness.run_steps(2);
    assert_eq!(harness.state().task().task.id, "envmap-3.1", "the slow click opened its task");
    harness.get_by_label("envmap-3.3 Task 3.3: the cube-map lookup").click();
    harness.run_steps(2);
    assert_eq!(harness.state().task().task.id, "envmap-3.3");
    assert_eq!(settled(&mut harness, "the lab's picture again"), own);

    harness.get_by_label("Parameters").click();
    harness.run_steps(2);
    harness.get_by_label("How wrong: against 16 samples a pixel").scroll_to_me();
    harness.run_steps(30);
    harness.get_by_label("How wrong: against 16 samples a pixel").click();
    harness.run_steps(2);
    let measured = |harness: &mut Harness<'_, Workbench>, what: &str| {
        step_until(harness, what, |a: &Workbench| {
            a.session().settled() && matches!(a.session().measurement(), Some((_, Ok(_), true)))
        });
        let Some((_, Ok(m), _)) = harness.state().session().measurement() else { panic!("waited for it") };
        let [yours, reference] = m.rmse();
        assert!(m.shadow().is_none(), "{what}: against the supersampled picture, not visibility");
        assert_eq!(yours, reference, "{what}: both sides measured alike");
        assert!(yours > 0.0, "{what}: one sample a pixel is not sixteen");
        harness.run_steps(2);
        assert!(harness.query_by_label("where yours is wrong: the redder, the larger the error").is_some());
        yours
    };
    let lab_error = measured(&mut harness, "the lab's faces measured");
    harness.get_by_label("256").scroll_to_me();
    harness.run_steps(30);
    harness.get_by_label("256").click();
    harness.run_steps(2);
    assert_eq!(harness.state().session().parameter(shadelab_render::Parameter::TextureSize), Some(256.0));
    let small = settled(&mut harness, "the 256² faces");
    let small_error = measured(&mut harness, "the 256² faces measured");
    assert!(small_error > lab_error, "luminance RMSE: {small_error} at 256², {lab_error} at 1024²");
    // Blurrier: the stars' brightest texels are averaged with the dark sky around them.
    let bright = |picture: &image::RgbaImage| picture.pixels().filter(|p| p[0] > 200 && p[1] > 200).count();
    assert!(bright(&small) < bright(&own), "bright pixels: {} at 256², {} at 1024²", bright(&small), bright(&own));
    harness.get_by_label("Reset to the lab's values").click();
    harness.run_steps(2);
    assert_eq!(settled(&mut harness, "the lab's picture again"), own);
}

/// The directions the fly camera moves in, relative to a view from `position` to `target`:
/// forward, right (of the picture) and up (of the picture).
fn view_axes(position: [f64; 3], target: [f64; 3]) -> [DVec3; 3] {
    let forward = (DVec3::from(target) - DVec3::from(position)).normalize();
    let right = forward.cross(DVec3::Y).normalize();
    [forward, right, right.cross(forward)]
}

/// Holds `key` for one frame; how far the camera moved.
fn fly(harness: &mut Harness<'_, Workbench>, key: egui::Key) -> DVec3 {
    let before = DVec3::from(harness.state().camera_position());
    harness.key_down(key);
    harness.step();
    harness.key_up(key);
    harness.step();
    DVec3::from(harness.state().camera_position()) - before
}

/// Whether `moved` is a step along `direction`.
fn along(moved: DVec3, direction: DVec3) -> bool {
    moved.length() > 1e-3 && moved.normalize().dot(direction) > 0.9999
}

/// Each of W/S, D/A and E/Q, held for a frame, moves the camera forward/back, right/left and
/// up/down of the view from `position` to `target`.
fn keys_fly_relative_to_the_view(harness: &mut Harness<'_, Workbench>, position: [f64; 3], target: [f64; 3]) {
    use egui::Key;
    let [forward, right, up] = view_axes(position, target);
    for (key, direction) in
        [(Key::W, forward), (Key::S, -forward), (Key::D, right), (Key::A, -right), (Key::E, up), (Key::Q, -up)]
    {
        let moved = fly(harness, key);
        assert!(along(moved, direction), "{key:?} moved the camera by {moved:?}, not along {direction:?}");
    }
}

/// The pixel inspector, the lab's keys and Check's jump to a failing view, on a known mistake
/// of Task 2.3 (v not flipped): a click on the picture lists both sides' values and names the
/// shadow-map coordinates; the keys turn and move the camera relative to the view, reset it,
/// play and pause the light and switch PCF and the depth map; a failing view in Check's result
/// moves the camera, time and view there from elsewhere, side by side.
fn the_inspector_keys_and_jump() {
    let root = workspace_root();
    let scratch = tempfile::tempdir().unwrap();
    let shaders = scratch.path().join("shaders");
    copy_dir(&root.join("solutions"), &shaders);
    let file = shaders.join("shadow/shadow.wgsl");
    let mistake = std::fs::read_to_string(root.join("tasks/mutations/shadow-2.3/wrong-v-not-flipped.wgsl")).unwrap();
    let spliced =
        shadelab_render::shader::splice(&std::fs::read_to_string(&file).unwrap(), &mistake, &["shadow_map_coords"]);
    std::fs::write(&file, spliced.unwrap()).unwrap();
    let mut harness = workbench(shaders.clone(), "shadow-2.3", PATIENT);
    step_until(&mut harness, "the first frame", |a: &Workbench| a.session().settled());
    for label in ["yours", "reference", "final image", "shadow term", "depth map (T)"] {
        assert!(harness.query_by_label(label).is_some(), "`{label}` is shown");
    }

    // The shadow-term view, with its colours explained.
    harness.get_by_label("shadow term").click();
    // The click is taken at the end of its frame; the next one draws what it changed.
    harness.run_steps(2);
    assert_eq!(harness.state().session().switches().view, View::ShadowTerm);
    assert!(harness.query_by_label_contains("where the surface faces away from the light: not judged").is_some());
    step_until(&mut harness, "the shadow term", |a: &Workbench| a.session().settled());

    // A click on the picture: both sides' values, the first difference named.
    // At the middle of the student's half, a little below the centre: the floor beside the figure.
    let picture = harness.get_by_label("the picture").rect();
    let at = picture.min + egui::vec2(picture.width() * 0.25, picture.height() * 0.6);
    harness.hover_at(at);
    for pressed in [true, false] {
        let (button, modifiers) = (egui::PointerButton::Primary, egui::Modifiers::default());
        harness.event(egui::Event::PointerButton { pos: at, button, pressed, modifiers });
    }
    step_until(&mut harness, "the inspector's answer", |a| a.inspection().is_some());
    let comparison = harness.state().inspection().unwrap().as_ref().expect("the inspector reads the pixel");
    assert!(!comparison.rows.is_empty(), "a surface is under the centre of the picture");
    let first = comparison.first_difference().expect("the mistake shows at the centre");
    assert_eq!(first.value.task, Some("shadow-2.3"), "{}", comparison.summary());
    for label in ["Pixel inspector", "yours", "reference", "shadow-map coords (shadow-2.3)", "eye-space position"] {
        assert!(harness.query_all_by_label(label).next().is_some(), "the panel shows `{label}`");
    }
    assert!(harness.query_by_label_contains("The first value that differs").is_some());
    harness.state_mut().handle(Event::CloseInspector);
    harness.step();

    // The lab's keys. W moves along the lab camera's view; a drag turns it, so W then moves
    // elsewhere; R puts it back where the lab's camera stands, looking where it looks.
    let task = harness.state().task().task.clone();
    let lens = harness.state().task().scene.camera.clone();
    let [forward, ..] = view_axes(lens.position, lens.target);
    assert!(along(fly(&mut harness, egui::Key::W), forward), "W moves along the lab camera's view");
    let picture = harness.get_by_label("the picture").rect();
    let from = picture.center();
    let (button, modifiers) = (egui::PointerButton::Primary, egui::Modifiers::default());
    harness.hover_at(from);
    harness.event(egui::Event::PointerButton { pos: from, button, pressed: true, modifiers });
    harness.hover_at(from + egui::vec2(80.0, 30.0));
    harness.event(egui::Event::PointerButton { pos: from + egui::vec2(80.0, 30.0), button, pressed: false, modifiers });
    harness.step();
    let turned = fly(&mut harness, egui::Key::W);
    assert!(turned.length() > 1e-3 && !along(turned, forward), "a drag turned the camera: W moved by {turned:?}");
    harness.key_press(egui::Key::R);
    harness.step();
    assert_eq!(harness.state().camera_position(), lens.position, "R: back where the lab's camera stands");
    assert!(along(fly(&mut harness, egui::Key::W), forward), "R: looking where the lab's camera looks");

    // Space plays the light: time runs while it plays, and stands while it is paused.
    let still = harness.state().session().time();
    harness.key_press(egui::Key::Space);
    harness.step();
    assert!(harness.state().session().playing(), "Space plays");
    harness.run_steps(3);
    let played = harness.state().session().time();
    assert!(played > still + 0.1, "the time ran from {still} to {played} while playing");
    harness.key_press(egui::Key::Space);
    harness.step();
    assert!(!harness.state().session().playing(), "Space pauses");
    let paused = harness.state().session().time();
    harness.run_steps(3);
    assert_eq!(harness.state().session().time(), paused, "the time stands while paused");

    // P switches PCF, T the depth map, and back.
    let pcf = harness.state().session().switches().pcf;
    harness.key_press(egui::Key::P);
    harness.step();
    assert_eq!(harness.state().session().switches().pcf, !pcf, "P switches PCF");
    harness.key_press(egui::Key::T);
    harness.step();
    assert_eq!(harness.state().session().switches().view, View::DepthMap, "T shows the depth map");
    harness.key_press(egui::Key::T);
    harness.step();
    assert_eq!(harness.state().session().switches().view, View::Final, "T again, the final image");
    harness.key_press(egui::Key::T);
    harness.step();

    // Check, then a failing view with a camera of its own. The workbench stands elsewhere
    // (the camera moved, the light played, the depth map and PCF on): the jump moves each.
    harness.get_by_label("Check this task (public views)").click();
    step_until(&mut harness, "the check", |a| a.session().report().is_some());
    let report = harness.state().session().report().cloned().unwrap().expect("the check runs");
    let spec = |name: &str| task.views.public.iter().find(|v| v.name == name).unwrap().clone();
    let failing = report
        .views
        .iter()
        .find(|v| !v.isolated.passed && spec(&v.view).camera.is_some())
        .expect("a failing view with a camera of its own")
        .clone();
    let spec = spec(&failing.view);
    let pose = spec.camera.clone().unwrap();
    let output = spec.outputs.as_ref().unwrap_or(&task.outputs)[0];
    let pcf = spec.pcf.unwrap_or(task.pcf);
    let away = harness.state();
    assert!(
        away.session().time() != spec.time
            && away.session().switches().view != output.view()
            && away.session().switches().pcf != pcf
    );
    assert_ne!(away.camera_position(), pose.position);
    harness.get_by_label_contains(&format!("{} ({}):", failing.view, failing.output)).click();
    harness.step();
    let there = harness.state();
    assert_eq!(there.session().time(), spec.time, "the jump sets the view's time");
    assert_eq!(there.session().compare(), CompareMode::SideBySide);
    assert_eq!(there.session().switches().view, output.view(), "the jump shows the view's output");
    assert_eq!(there.session().switches().pcf, pcf, "the jump sets the view's PCF");
    let at = there.camera_position();
    assert!((0..3).all(|i| (at[i] - pose.position[i]).abs() < 1e-6), "the camera at {at:?}, not {:?}", pose.position);
    step_until(&mut harness, "the failing view's frame", |a: &Workbench| a.session().settled());
    assert_ne!(harness.state().student_image(), harness.state().reference_image());
    // Looking at the view's target: the keys move relative to that view.
    keys_fly_relative_to_the_view(&mut harness, pose.position, pose.target);
}

/// The parameters panel with the reference's code on both sides: a bias far below the range
/// the tasks accept stripes the lit surfaces with acne in both pictures alike and the measured
/// acne share rises, reset brings the lab's own picture back, and a 256² map changes the shadow
/// and raises the error against exact visibility; a saved view brings its camera and its
/// parameters back, and a screenshot of the window is saved under a name that says them.
fn the_parameters_panel() {
    let scratch = tempfile::tempdir().unwrap();
    let shaders = scratch.path().join("shaders");
    copy_dir(&workspace_root().join("solutions"), &shaders);
    let mut harness = workbench(shaders, "shadow-2.4", PATIENT);
    step_until(&mut harness, "the first frame", |a: &Workbench| a.session().settled());
    harness.get_by_label("shadow term").click();
    harness.run_steps(2);
    let settled = |harness: &mut Harness<'_, Workbench>, what: &str| {
        step_until(harness, what, |a: &Workbench| a.session().settled());
        let (student, reference) = (harness.state().student_image(), harness.state().reference_image());
        assert_eq!(student, reference, "{what}: both pictures drawn with the same parameters");
        student.cloned().unwrap()
    };
    let own = settled(&mut harness, "the shadow term");
    // Shadowed: dark, and not the blue of surfaces facing away from the light.
    let shadowed = |picture: &image::RgbaImage| picture.pixels().filter(|p| p[0] < 128 && p[2] < 128).count();

    harness.get_by_label("Parameters").click();
    harness.run_steps(2);
    assert!(harness.query_by_label("the tasks accept 0.0005 to 0.003").is_some(), "the accepted range is marked");
    harness.get_by_label("How wrong: against exact visibility").click();
    harness.run_steps(2);
    // The measurement of the picture on screen, once it has come: the same code on both sides.
    let measured = |harness: &mut Harness<'_, Workbench>, what: &str| {
        step_until(harness, what, |a: &Workbench| {
            a.session().settled() && matches!(a.session().measurement(), Some((_, Ok(_), true)))
        });
        let Some((_, Ok(m), _)) = harness.state().session().measurement() else { panic!("waited for it") };
        let m = (**m).clone();
        let [yours, reference] = m.shadow().expect("measured against visibility");
        assert_eq!(yours, reference, "{what}: both sides measured alike");
        harness.run_steps(2);
        assert!(harness.query_by_label("where yours is wrong: acne red, missing shadow blue").is_some());
        m
    };
    let lab = measured(&mut harness, "the lab's picture measured");
    let slider = harness.get_by_role_and_label(egui::accesskit::Role::Slider, "depth bias");
    slider.set_value_accesskit(2e-5);
    harness.run_steps(2);
    let acne = settled(&mut harness, "the picture with the small bias");
    let striped = measured(&mut harness, "the small bias measured");
    let acne_share = |m: &shadelab_workbench::Measurement| m.shadow().unwrap()[0].acne_share();
    assert!(
        acne_share(&striped) > acne_share(&lab) + 0.02,
        "the acne share: {} with the small bias, {} with the lab's",
        acne_share(&striped),
        acne_share(&lab)
    );
    assert!(
        shadowed(&acne) > shadowed(&own) + 2000,
        "acne: {} shadowed pixels against {} with the lab's bias",
        shadowed(&acne),
        shadowed(&own)
    );

    harness.get_by_label("Reset to the lab's values").click();
    harness.run_steps(2);
    assert!(harness.state().session().tuning().is_empty());
    assert_eq!(settled(&mut harness, "the lab's own picture again"), own);

    // The 5x5 kernel in both pictures: a wider penumbra than the lab's.
    harness.get_by_label("5x5").click();
    harness.run_steps(2);
    assert_eq!(harness.state().session().parameter(shadelab_render::Parameter::ShadowFilter), Some(3.0));
    let grey = |picture: &image::RgbaImage| picture.pixels().filter(|p| p[0] > 20 && p[0] < 235 && p[2] < 200).count();
    let wide = settled(&mut harness, "the 5x5 kernel");
    assert!(grey(&wide) > grey(&own), "penumbra pixels: {} with 5x5, {} with the lab's", grey(&wide), grey(&own));
    harness.get_by_label("Reset to the lab's values").click();
    harness.run_steps(2);
    assert_eq!(settled(&mut harness, "the lab's own filter again"), own);

    harness.get_by_label("256").click();
    harness.run_steps(2);
    assert_ne!(settled(&mut harness, "the 256² map"), own, "the coarser map moves the shadow's edge");
    let coarse = measured(&mut harness, "the 256² map measured");
    assert!(
        coarse.rmse()[0] > lab.rmse()[0],
        "the visibility RMSE: {} at 256², {} at 1024²",
        coarse.rmse()[0],
        lab.rmse()[0]
    );

    // A saved view: the camera flown away comes back to it, with the view's parameters.
    // Scrolled into sight first: the left column scrolls, and a click lands where the link
    // is once the scrolling has ended.
    let click_in_sight = |harness: &mut Harness<'_, Workbench>, label: &str| {
        harness.get_by_label_contains(label).scroll_to_me();
        harness.run_steps(30);
        harness.get_by_label_contains(label).click();
        harness.run_steps(2);
    };
    click_in_sight(&mut harness, "Views");
    click_in_sight(&mut harness, "Save this view");
    let saved = harness.state().camera_position();
    harness.state_mut().handle(Event::ResetParameters);
    fly(&mut harness, egui::Key::W);
    assert_ne!(harness.state().camera_position(), saved, "W flew the camera");
    click_in_sight(&mut harness, "view 1 (t = ");
    assert_eq!(harness.state().camera_position(), saved, "the saved view's camera");
    assert_eq!(harness.state().session().parameter(shadelab_render::Parameter::ShadowMapSize), Some(256.0));

    // A screenshot of the window, named by what it shows, beside the student's folder.
    let name = shadelab_widgets::screenshot_name(harness.state().session());
    assert!(name.starts_with("shadelab-shadow-2.4-t") && name.contains("-shadow.map_size=256-"), "{name}");
    click_in_sight(&mut harness, "Save a screenshot");
    harness.run_steps(2);
    let path = scratch.path().join(&name);
    assert!(harness.query_by_label(&format!("saved {}", path.display())).is_some(), "the screenshot's place is said");
    let shot = image::open(&path).expect("a PNG").to_rgba8();
    assert_eq!(shot.dimensions(), (1280, 800), "the whole window");
    assert!(shot.pixels().any(|p| p[0] > 200 && p[1] > 200), "with its pictures");

    // The next run on the same folder has the saved view, its camera and its parameters.
    drop(harness);
    let mut next = workbench(scratch.path().join("shaders"), "shadow-2.4", PATIENT);
    step_until(&mut next, "the next run's first frame", |a: &Workbench| a.session().settled());
    assert_eq!(next.state().session().saved_views().count(), 1, "the view kept beside the student's folder");
    next.state_mut().handle(Event::RestoreView(0));
    assert_eq!(next.state().camera_position(), saved, "its camera");
    assert_eq!(next.state().session().parameter(shadelab_render::Parameter::ShadowMapSize), Some(256.0));
}
