//! The workbench driven as a student would, headless through egui_kittest's wgpu renderer on
//! lavapipe: tasks, compare modes, the lab's keys, a broken save and its fix.

mod common;

use common::{copy_dir, step_until, workbench, workbench_in};
use egui_kittest::kittest::Queryable;
use shadelab::{CompareMode, ShaderStatus, TaskStatus, Workbench};
use shadelab_render::{View, workspace_root};
use std::path::PathBuf;
use std::time::Duration;

/// The watchdog of these sessions. The watchdog has its own test (watchdog.rs); here a loaded
/// machine, whose first frame of the 1024² sky in a debug build can outlast the workbench's
/// 5 s, must not trip it and leave a paused picture in the snapshot.
const PATIENT: Duration = Duration::from_secs(60);

#[test]
fn a_student_session() {
    student_session(workspace_root(), "checkout", true);
}

/// The same session in the bundle a course hands out, which has no solutions/ and no
/// mutation files: the reference comes from its pack, and Check still grades.
#[test]
fn a_student_session_in_a_bundle() {
    let bundle = std::env::temp_dir().join(format!("shadelab-workbench-bundle-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&bundle);
    shadelab_grade::bundle::write(&workspace_root(), &bundle).unwrap();
    assert!(!bundle.join("solutions").exists() && !bundle.join("tasks/mutations").exists());
    student_session(bundle.clone(), "bundle", false);
    let _ = std::fs::remove_dir_all(&bundle);
}

/// `snapshot`: compare the window with the committed snapshot at the end (the checkout's
/// instructions list hidden views a bundle's do not, so only the checkout's window is it).
fn student_session(root: PathBuf, name: &str, snapshot: bool) {
    let shaders = std::env::temp_dir().join(format!("shadelab-workbench-session-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&shaders);
    copy_dir(&root.join("shaders"), &shaders);
    let mut harness = workbench_in(root, shaders.clone(), "shadow-2.4", PATIENT);

    step_until(&mut harness, "the first frame", |a| {
        a.frame_id().is_some() && matches!(a.status, ShaderStatus::Good { .. })
    });
    // The task panel's live status: the handout fails every shadow task's public views.
    let shadow_tasks = |a: &Workbench| {
        a.tasks()
            .iter()
            .filter(|t| t.lab().name() == "shadow")
            .map(|t| a.task_status.get(&t.task.id).copied())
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
        assert_eq!(harness.state().compare(), mode);
    }

    // Check: the selected task on its public views, with the known mistake's hint.
    harness.get_by_label("Check (public views)").click();
    step_until(&mut harness, "the check", |a| a.check.is_some());
    let report = harness.state().check.clone().unwrap().expect("the check runs");
    assert!(!report.passed && report.diagnosis.is_some(), "the handout fails Task 2.4 with a diagnosis");

    // A broken save: the error panel lists it at the right line, the last good picture stays.
    let before = harness.state().student_image().cloned().unwrap();
    let file = shaders.join("shadow/shadow.wgsl");
    let good = std::fs::read_to_string(&file).unwrap();
    let broken = good.replacen("    return 1.0;\n}", "    return 1.0 +;\n}", 1);
    let line = broken.lines().position(|l| l.contains("return 1.0 +;")).unwrap() as u32 + 1;
    std::fs::write(&file, &broken).unwrap();
    step_until(&mut harness, "the diagnostics", |a| matches!(a.status, ShaderStatus::Broken(_)));
    let ShaderStatus::Broken(diagnostics) = &harness.state().status else { unreachable!() };
    assert_eq!((diagnostics[0].path.as_path(), diagnostics[0].line), (file.as_path(), line));
    assert!(harness.query_by_label_contains("showing the last good shader").is_some());
    assert!(shadow_tasks(harness.state()).iter().all(|s| *s == Some(TaskStatus::CompileError)));
    let id = harness.state().frame_id();
    harness.state_mut().set_time(2.5); // a new frame still renders, with the last good shader
    step_until(&mut harness, "a frame with the last good shader", |a| a.frame_id() != id);
    // Not the neutral grey the worker shows when no shader ever compiled: the last good one drew it.
    let after = harness.state().student_image().unwrap();
    assert!(after.pixels().any(|p| p.0 != [60, 60, 60, 255]) && !before.pixels().all(|p| p.0 == [60, 60, 60, 255]));

    // The fix clears it.
    std::fs::write(&file, &good).unwrap();
    step_until(&mut harness, "the fix to compile", |a| matches!(a.status, ShaderStatus::Good { .. }));
    assert!(harness.query_by_label_contains("showing the last good shader").is_none());
    step_until(&mut harness, "the statuses after the fix", |a| {
        shadow_tasks(a).iter().all(|s| *s == Some(TaskStatus::Failing))
    });

    // Another lab, and its filtering keys.
    harness.get_by_label("envmap-3.3 Task 3.3: the cube-map lookup").click();
    step_until(&mut harness, "the environment lab", |a| a.task().task.id == "envmap-3.3");
    harness.key_press(egui::Key::I);
    harness.step();
    assert_eq!(harness.state().switches.sampling.anisotropy, 1, "anisotropy is refused without mipmaps");
    assert!(harness.state().notice.as_deref().is_some_and(|n| n.contains("mipmapping")));
    harness.key_press(egui::Key::M);
    harness.step();
    harness.key_press(egui::Key::I);
    harness.step();
    assert!(harness.state().switches.sampling.mipmaps && harness.state().switches.sampling.anisotropy == 16);
    let id = harness.state().frame_id();
    step_until(&mut harness, "a frame with mipmaps and anisotropy", |a| a.frame_id() != id && a.frame_id().is_some());
    harness.key_press(egui::Key::M);
    harness.step();
    assert_eq!(
        (harness.state().switches.sampling.mipmaps, harness.state().switches.sampling.anisotropy),
        (false, 1),
        "M off takes anisotropy with it"
    );

    // The whole window, checked against the committed snapshot (UPDATE_SNAPSHOTS=1 remakes it).
    harness.state_mut().readouts = false;
    step_until(&mut harness, "the environment lab's statuses", |a| {
        a.tasks()
            .iter()
            .filter(|t| t.lab().name() == "envmap")
            .all(|t| a.task_status.get(&t.task.id) == Some(&TaskStatus::Failing))
    });
    harness.state_mut().set_time(0.0);
    step_until(&mut harness, "the final frame", Workbench::settled);
    harness.state_mut().notice = None;
    harness.step();
    // The snapshot was made on llvmpipe; another rasterizer antialiases text and edges
    // otherwise, so the comparison (its tolerance measured there) only holds on it.
    let adapter = shadelab_render::Gpu::headless().unwrap().summary();
    println!("adapter: {adapter}");
    if !snapshot {
        println!("no snapshot for the {name}'s window");
    } else if adapter.is_llvmpipe() {
        harness.snapshot_options(
            "envmap_side_by_side",
            &egui_kittest::SnapshotOptions::new().threshold(1.5).max_failed_pixels(2000),
        );
    } else {
        println!("snapshot comparison skipped: the snapshot and its tolerance are llvmpipe's, not {adapter}'s");
    }

    let _ = std::fs::remove_dir_all(&shaders);
}

/// The normal-mapping lab, which only its description and its data add, in the workbench: its
/// switches, the student's render beside the reference's, the live statuses and a mistake.
#[test]
fn the_normal_mapping_lab_in_the_workbench() {
    let shaders = std::env::temp_dir().join(format!("shadelab-workbench-normalmap-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&shaders);
    copy_dir(&workspace_root().join("solutions"), &shaders);
    let mut harness = workbench(shaders.clone(), "normalmap-4.2", PATIENT);
    step_until(&mut harness, "the first frame", |a| {
        a.frame_id().is_some() && matches!(a.status, ShaderStatus::Good { .. })
    });
    assert!(harness.query_by_label("Mipmaps (M)").is_some() && harness.query_by_label("Anisotropic 16x (I)").is_some());
    assert!(harness.query_by_label("PCF (P)").is_none(), "the shadow lab's switches are not this lab's");
    step_until(&mut harness, "the final frame", Workbench::settled);
    assert_eq!(harness.state().student_image(), harness.state().reference_image(), "the reference's own code");

    let statuses = |a: &Workbench, want: TaskStatus| {
        a.tasks().iter().filter(|t| t.lab().name() == "normalmap").all(|t| {
            let expected = if t.task.id == "normalmap-4.2" { want } else { TaskStatus::Passing };
            a.task_status.get(&t.task.id) == Some(&expected)
        })
    };
    step_until(&mut harness, "every task passing", |a| statuses(a, TaskStatus::Passing));

    harness.key_press(egui::Key::M);
    harness.step();
    assert!(harness.state().switches.sampling.mipmaps, "M switches the normal map's mipmaps");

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
    step_until(&mut harness, "the frame of the mistake", Workbench::settled);
    assert_ne!(harness.state().student_image(), harness.state().reference_image());
    let _ = std::fs::remove_dir_all(&shaders);
}

/// The pixel inspector and Check's jump to a failing view, on a known mistake of Task 2.3
/// (v not flipped): a click on the picture lists both sides' values and names the shadow-map
/// coordinates; a failing view in Check's result moves the camera there, side by side.
#[test]
fn the_pixel_inspector_and_the_jump_to_a_failing_view() {
    let root = workspace_root();
    let shaders = std::env::temp_dir().join(format!("shadelab-workbench-inspector-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&shaders);
    copy_dir(&root.join("solutions"), &shaders);
    let file = shaders.join("shadow/shadow.wgsl");
    let mistake = std::fs::read_to_string(root.join("tasks/mutations/shadow-2.3/wrong-v-not-flipped.wgsl")).unwrap();
    let spliced =
        shadelab_render::shader::splice(&std::fs::read_to_string(&file).unwrap(), &mistake, &["shadow_map_coords"]);
    std::fs::write(&file, spliced.unwrap()).unwrap();
    let mut harness = workbench(shaders.clone(), "shadow-2.3", PATIENT);
    step_until(&mut harness, "the first frame", Workbench::settled);
    for label in ["yours", "reference", "final image", "shadow term", "depth map (T)"] {
        assert!(harness.query_by_label(label).is_some(), "`{label}` is shown");
    }

    // The shadow-term view, with its colours explained.
    harness.get_by_label("shadow term").click();
    harness.step();
    assert_eq!(harness.state().switches.view, View::ShadowTerm);
    assert!(harness.query_by_label_contains("where the surface faces away from the light: not judged").is_some());
    step_until(&mut harness, "the shadow term", Workbench::settled);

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

    // Check, then its failing view: the camera, time and output move there.
    harness.get_by_label("Check (public views)").click();
    step_until(&mut harness, "the check", |a| a.check.is_some());
    let report = harness.state().check.clone().unwrap().expect("the check runs");
    let failing = report.views.iter().find(|v| !v.isolated.passed).expect("a failing view").clone();
    let before = harness.state().camera_position();
    harness.get_by_label_contains(&format!("{} ({}):", failing.view, failing.output)).click();
    harness.step();
    let task = harness.state().task().task.clone();
    let spec = task.views.public.iter().find(|v| v.name == failing.view).unwrap();
    assert_eq!(harness.state().time, spec.time);
    assert_eq!(harness.state().compare(), CompareMode::SideBySide);
    let output = spec.outputs.as_ref().unwrap_or(&task.outputs)[0];
    assert_eq!(harness.state().switches.view, output.view());
    if let Some(pose) = &spec.camera {
        assert_ne!(harness.state().camera_position(), before);
        let at = harness.state().camera_position();
        assert!((0..3).all(|i| (at[i] - pose.position[i]).abs() < 1e-6), "{at:?} is {:?}", pose.position);
    }
    step_until(&mut harness, "the failing view's frame", Workbench::settled);
    assert_ne!(harness.state().student_image(), harness.state().reference_image());
    let _ = std::fs::remove_dir_all(&shaders);
}
