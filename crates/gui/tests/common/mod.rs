//! Helpers the workbench tests share: a folder copy, a harness around the workbench, and
//! stepping it until something holds.
#![allow(dead_code)]

use egui_kittest::Harness;
use shadelab::{CompareMode, Options, Workbench};
use shadelab_render::workspace_root;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Copies a folder tree (a submission, a lab folder); a test fails when it cannot.
pub fn copy_dir(from: &Path, to: &Path) {
    shadelab_grade::copy_dir(from, to).unwrap();
}

/// Steps the UI until `done` holds (the worker renders and compiles on its own thread).
pub fn step_until(harness: &mut Harness<'_, Workbench>, what: &str, done: impl Fn(&Workbench) -> bool) {
    let started = Instant::now();
    while !done(harness.state()) {
        assert!(started.elapsed() < Duration::from_secs(60), "timed out waiting for {what}");
        harness.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.step();
}

pub fn workbench(shaders: PathBuf, task: &str, watchdog: Duration) -> Harness<'static, Workbench> {
    workbench_in(workspace_root(), shaders, task, watchdog)
}

/// The workbench on the tasks, reference and assets of `root`: a checkout or a student bundle.
pub fn workbench_in(root: PathBuf, shaders: PathBuf, task: &str, watchdog: Duration) -> Harness<'static, Workbench> {
    let options = Options { root, shaders, task: Some(task.into()), compare: CompareMode::SideBySide, watchdog };
    let app = Workbench::new(&egui::Context::default(), options).unwrap();
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app)
}
