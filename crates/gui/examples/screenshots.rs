//! The README's screenshots of the workbench, taken from the real window rendered headless
//! (egui_kittest's wgpu renderer on the same adapter the workbench uses):
//!
//! `cargo run --release -p shadelab --example screenshots -- docs/images`
//!
//! A wrong Task 2.3 (v not flipped) in the shadow-term view with the pixel inspector open, the
//! same after Check's jump to a failing view, the environment lab's reference reflection, and
//! the parameters panel with a small bias measured against exact visibility.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::{CompareMode, Event, Options, Workbench};
use shadelab_render::{Parameter, View, workspace_root};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn main() {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "docs/images".into()));
    let root = workspace_root();
    let shaders = std::env::temp_dir().join(format!("shadelab-screenshots-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&shaders);
    shadelab_grade::copy_dir(&root.join("solutions"), &shaders).expect("a copy of the reference");
    let file = shaders.join("shadow/shadow.wgsl");
    let mistake = std::fs::read_to_string(root.join("tasks/mutations/shadow-2.3/wrong-v-not-flipped.wgsl")).unwrap();
    let spliced =
        shadelab_render::shader::splice(&std::fs::read_to_string(&file).unwrap(), &mistake, &["shadow_map_coords"]);
    std::fs::write(&file, spliced.unwrap()).unwrap();

    let mut harness = workbench(&root, &shaders, "shadow-2.3", 800.0);
    harness.state_mut().readouts = false;
    step_until(&mut harness, |a: &Workbench| a.session().settled());
    harness.state_mut().handle(Event::ShowView(View::ShadowTerm));
    step_until(&mut harness, |a: &Workbench| a.session().settled());
    let picture = harness.get_by_label("the picture").rect();
    let at = picture.min + egui::vec2(picture.width() * 0.25, picture.height() * 0.6);
    harness.hover_at(at);
    for pressed in [true, false] {
        let (button, modifiers) = (egui::PointerButton::Primary, egui::Modifiers::default());
        harness.event(egui::Event::PointerButton { pos: at, button, pressed, modifiers });
    }
    step_until(&mut harness, |a| a.inspection().is_some());
    save(&mut harness, &out.join("workbench-inspector.png"));

    harness.get_by_label("Check this task (public views)").click();
    step_until(&mut harness, |a| a.session().report().is_some());
    let report = harness.state().session().report().cloned().unwrap().expect("the check runs");
    if let Some(failing) = report.views.iter().rev().find(|v| !v.isolated.passed) {
        harness.get_by_label_contains(&format!("{} ({}):", failing.view, failing.output)).click();
        step_until(&mut harness, |a: &Workbench| a.session().settled());
        step_until(&mut harness, |a| a.inspection().is_some());
    }
    save(&mut harness, &out.join("workbench-check-jump.png"));

    let mut harness = workbench(&root, &shaders, "shadow-2.4", 900.0);
    harness.state_mut().readouts = false;
    step_until(&mut harness, |a: &Workbench| a.session().settled());
    harness.get_by_label("Parameters").click();
    harness.state_mut().handle(Event::Tune(Parameter::ShadowBias, 2e-4));
    harness.state_mut().handle(Event::Measure(true));
    step_until(&mut harness, |a: &Workbench| {
        a.session().settled() && matches!(a.session().measurement(), Some((_, Ok(_), true)))
    });
    harness.get_by_label("How wrong: against exact visibility").scroll_to_me();
    step_until(&mut harness, |a: &Workbench| a.session().settled());
    save(&mut harness, &out.join("workbench-parameters.png"));

    let mut harness = workbench(&root, &shaders, "envmap-3.2", 800.0);
    harness.state_mut().readouts = false;
    step_until(&mut harness, |a: &Workbench| a.session().settled());
    save(&mut harness, &out.join("workbench-environment.png"));
    let _ = std::fs::remove_dir_all(&shaders);
}

/// The workbench in a window 1280 wide and `height` tall.
fn workbench(root: &Path, shaders: &Path, task: &str, height: f32) -> Harness<'static, Workbench> {
    let options = Options {
        root: root.to_owned(),
        shaders: shaders.to_owned(),
        task: Some(task.into()),
        compare: CompareMode::SideBySide,
        watchdog: shadelab::WATCHDOG,
    };
    let app = Workbench::new(&egui::Context::default(), options).expect("the workbench starts");
    Harness::builder()
        .with_size(egui::vec2(1280.0, height))
        .wgpu()
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app)
}

fn step_until(harness: &mut Harness<'_, Workbench>, done: impl Fn(&Workbench) -> bool) {
    let started = Instant::now();
    while !done(harness.state()) {
        assert!(started.elapsed() < Duration::from_secs(120), "the workbench did not settle");
        harness.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    for _ in 0..3 {
        harness.step();
    }
}

fn save(harness: &mut Harness<'_, Workbench>, path: &Path) {
    let image = harness.render().expect("the window renders");
    image.save(path).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    println!("wrote {}", path.display());
}
