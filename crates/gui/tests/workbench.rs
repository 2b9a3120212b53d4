//! The workbench driven as a student would, headless through egui_kittest's wgpu renderer on
//! lavapipe: tasks, compare modes, the lab's keys, a broken save and its fix.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::{CompareMode, Options, ShaderStatus, TaskStatus, Workbench};
use shadelab_render::workspace_root;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Steps the UI until `done` holds (the worker renders and compiles on its own thread).
fn step_until(harness: &mut Harness<'_, Workbench>, what: &str, done: impl Fn(&Workbench) -> bool) {
    let started = Instant::now();
    while !done(harness.state()) {
        assert!(started.elapsed() < Duration::from_secs(60), "timed out waiting for {what}");
        harness.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.step();
}

fn workbench(shaders: PathBuf, task: &str, watchdog: Duration) -> Harness<'static, Workbench> {
    let options = Options {
        root: workspace_root(),
        shaders,
        task: Some(task.into()),
        compare: CompareMode::SideBySide,
        watchdog,
    };
    let app = Workbench::new(&egui::Context::default(), options).unwrap();
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app)
}

#[test]
fn a_student_session() {
    let shaders = std::env::temp_dir().join(format!("shadelab-workbench-session-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&shaders);
    copy_dir(&workspace_root().join("shaders"), &shaders);
    let mut harness = workbench(shaders.clone(), "shadow-2.4", shadelab::WATCHDOG);

    step_until(&mut harness, "the first frame", |a| {
        a.frame_id().is_some() && matches!(a.status, ShaderStatus::Good { .. })
    });
    // The task panel's live status: the handout fails every shadow task's public views.
    let shadow_tasks = |a: &Workbench| {
        a.tasks()
            .iter()
            .filter(|t| t.lab() == "shadow")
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
        assert_eq!(harness.state().compare, mode);
    }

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
    assert_eq!(harness.state().sampling.anisotropy, 1, "anisotropy is refused without mipmaps");
    assert!(harness.state().notice.as_deref().is_some_and(|n| n.contains("mipmapping")));
    harness.key_press(egui::Key::M);
    harness.step();
    harness.key_press(egui::Key::I);
    harness.step();
    assert!(harness.state().sampling.mipmaps && harness.state().sampling.anisotropy == 16);
    let id = harness.state().frame_id();
    step_until(&mut harness, "a frame with mipmaps and anisotropy", |a| a.frame_id() != id && a.frame_id().is_some());
    harness.key_press(egui::Key::M);
    harness.step();
    assert_eq!(
        (harness.state().sampling.mipmaps, harness.state().sampling.anisotropy),
        (false, 1),
        "M off takes anisotropy with it"
    );

    // The whole window, checked against the committed snapshot (UPDATE_SNAPSHOTS=1 remakes it).
    harness.state_mut().readouts = false;
    step_until(&mut harness, "the environment lab's statuses", |a| {
        a.tasks()
            .iter()
            .filter(|t| t.lab() == "envmap")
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
    if adapter.is_llvmpipe() {
        harness.snapshot_options(
            "envmap_side_by_side",
            &egui_kittest::SnapshotOptions::new().threshold(1.5).max_failed_pixels(2000),
        );
    } else {
        println!("snapshot comparison skipped: the snapshot and its tolerance are llvmpipe's, not {adapter}'s");
    }

    let _ = std::fs::remove_dir_all(&shaders);
}

#[test]
fn a_shader_that_runs_too_long_is_given_up_on_and_the_next_save_resumes() {
    let shaders = std::env::temp_dir().join(format!("shadelab-workbench-watchdog-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&shaders);
    copy_dir(&workspace_root().join("solutions"), &shaders);
    // How long the slow shader below stalls a frame, and so every bound here, was measured on
    // llvmpipe; a GPU runs it in milliseconds and the watchdog never fires.
    let adapter = shadelab_render::Gpu::headless().unwrap().summary();
    println!("adapter: {adapter}");
    if !adapter.is_llvmpipe() {
        println!("skipped: the stalling shader is only slow on llvmpipe, not on {adapter}");
        return;
    }
    // Shorter than the workbench's 5 s, still far above a normal frame with a cold shader cache.
    let watchdog = Duration::from_secs(3);
    let mut harness = workbench(shaders.clone(), "envmap-3.3", watchdog);
    step_until(&mut harness, "the first frame", |a| {
        a.frame_id().is_some() && matches!(a.status, ShaderStatus::Good { .. })
    });

    // llvmpipe ends every invocation's loops after 65 535 iterations in all, so no loop is
    // endless there; this one stays just under that and keeps a frame busy for about a minute
    // and a half on two cores, far past the watchdog and past the bound below, so only a
    // worker that was really replaced can show the fix in time.
    let file = shaders.join("envmap/envmap.wgsl");
    let good = std::fs::read_to_string(&file).unwrap();
    let slow = good.replacen(
        "fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {",
        "fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {\n    var n = 1u;\n    for (var i = 0u; i < 60000u; i++) { n = n * 1664525u + 1013904223u; }\n    if n == 7u { discard; }",
        1,
    );
    assert_ne!(slow, good);
    let saved = Instant::now();
    std::fs::write(&file, &slow).unwrap();
    step_until(&mut harness, "the watchdog", |a| a.stalled.is_some());
    let noticed = saved.elapsed();
    println!(
        "noticed a frame that runs too long {:.1} s after the save (watchdog {watchdog:?})",
        noticed.as_secs_f64()
    );
    assert!(noticed >= watchdog && noticed < watchdog + Duration::from_secs(10), "{noticed:?}");
    assert!(harness.query_by_label_contains("Stopped waiting").is_some());

    // The fix: the next save brings the student's picture back, on a new worker, long before
    // the abandoned one could have finished its frame.
    let fixed = Instant::now();
    std::fs::write(&file, &good).unwrap();
    step_until(&mut harness, "the fix", |a| a.stalled.is_none() && matches!(a.status, ShaderStatus::Good { .. }));
    let id = harness.state().frame_id();
    harness.state_mut().set_time(1.0);
    step_until(&mut harness, "a frame after the fix", |a| a.frame_id() != id && a.settled());
    let recovered = fixed.elapsed();
    println!("the fixed shader rendered {:.1} s after its save", recovered.as_secs_f64());
    assert!(recovered < Duration::from_secs(20), "{recovered:?}");
    let student = harness.state().student_image().unwrap();
    assert!(student.pixels().any(|p| p.0 != [60, 60, 60, 255]), "the student's shaders render again");
    let _ = std::fs::remove_dir_all(&shaders);
}
