//! Sequences of events and the state and work they lead to, on the repository's own tasks,
//! without a GPU.

use super::*;
use crate::Mark;
use shadelab_grade::manifest::load_tasks;
use shadelab_grade::report::TaskReport;
use shadelab_render::Shown;

fn tasks() -> Vec<LoadedTask> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tasks");
    load_tasks(&root).expect("the repository's tasks load")
}

fn session(first: Option<&str>) -> Session {
    Session::new(tasks(), first, CompareMode::SideBySide).expect("a session")
}

fn renders(effects: &[Effect]) -> Vec<&Frame> {
    effects
        .iter()
        .filter_map(|e| match e {
            Effect::Render(frame) => Some(frame),
            _ => None,
        })
        .collect()
}

/// The frame asked for, drawn whole.
fn drawn(session: &mut Session) -> Vec<Effect> {
    let frame = session.frame();
    session.handle(Event::Drawn { frame, student: true, reference: true, whole: true });
    session.effects()
}

/// A report of `task` with the verdict `passed`.
fn report(task: &str, passed: bool) -> TaskReport {
    let json = serde_json::json!({
        "id": task, "title": task, "passed": passed, "score": if passed { 1.0 } else { 0.0 },
        "views": [], "diagnostics": [],
    });
    serde_json::from_value(json).expect("a report")
}

#[test]
fn it_opens_the_first_shadow_task_compiles_its_lab_and_draws() {
    let mut s = session(None);
    assert_eq!(s.lab().name(), "shadow");
    assert_eq!(*s.shaders(), ShaderStatus::Loading);
    let effects = s.effects();
    assert_eq!(effects[0], Effect::Compile { lab: s.lab(), scene: s.task().task.scene.clone() });
    let frames = renders(&effects);
    assert_eq!(frames.len(), 1);
    let frame = frames[0];
    assert_eq!((frame.id, frame.request.width, frame.request.height), (1, PICTURE[0], PICTURE[1]));
    assert_eq!(frame.request.time, START_TIME);
    assert_eq!(frame.request.msaa, Msaa::X4);
    assert_eq!(frame.shown, Shown::Both);
    assert_eq!(frame.scene, s.task().task.scene);
    assert_eq!(frame.request.camera, None, "the scene's own camera, as the grader draws it");
    assert!(s.effects().is_empty(), "nothing more until something changes");
    s.handle(Event::Turn { dx: 10.0, dy: 0.0 });
    let effects = drawn(&mut s);
    let turned = renders(&effects)[0].request.camera.as_ref().expect("the fly camera once it moved");
    assert_ne!(turned.target, s.scene().camera.target);
}

#[test]
fn an_unknown_task_names_the_known_ones() {
    let Err(e) = Session::new(tasks(), Some("shadow-9.9"), CompareMode::Student) else { panic!("opened") };
    let text = e.to_string();
    assert!(text.contains("shadow-9.9") && text.contains("shadow-2.4"), "{text}");
    assert!(matches!(Session::new(Vec::new(), None, CompareMode::Student), Err(SessionError::NoTasks)));
}

#[test]
fn a_moving_time_is_caught_up_with_not_queued() {
    let mut s = session(None);
    s.effects();
    for t in [2.1, 2.2, 2.3] {
        s.handle(Event::Time(t));
        assert!(renders(&s.effects()).is_empty(), "frame 1 is still being drawn");
    }
    let effects = drawn(&mut s);
    let frames = renders(&effects);
    assert_eq!(frames.len(), 1, "one frame for the three moves");
    assert_eq!((frames[0].id, frames[0].request.time), (2, 2.3));
    s.handle(Event::Time(TIME_RANGE + 1.0));
    assert!((s.time() - 1.0).abs() < 1e-9, "the time wraps: {}", s.time());
}

#[test]
fn a_good_compile_grades_the_lab_after_its_picture_and_takes_only_the_latest_answers() {
    let mut s = session(None);
    s.effects();
    s.handle(Event::Compiled(Ok(Duration::from_millis(40))));
    assert_eq!(*s.shaders(), ShaderStatus::Good { reload: Duration::from_millis(40) });
    assert!(!s.effects().iter().any(|e| matches!(e, Effect::CheckLab { .. })), "the picture comes first");
    let effects = drawn(&mut s);
    assert!(effects.contains(&Effect::CheckLab { lab: s.lab() }), "{effects:?}");
    let shadow: Vec<String> = s.tasks().iter().filter(|t| t.lab() == s.lab()).map(|t| t.task.id.clone()).collect();
    assert!(shadow.iter().all(|id| s.live(id) == Some(TaskStatus::Checking)));
    // A compile error arrives before the verdicts of the code before it: it stays.
    s.handle(Event::Compiled(Err(Vec::new())));
    assert!(shadow.iter().all(|id| s.live(id) == Some(TaskStatus::CompileError)));
    s.handle(Event::LabChecked(shadow.iter().map(|id| report(id, true)).collect()));
    assert!(shadow.iter().all(|id| s.live(id) == Some(TaskStatus::CompileError)), "a late answer is ignored");
    // The next good compile's verdicts count.
    s.handle(Event::Compiled(Ok(Duration::ZERO)));
    s.effects();
    drawn(&mut s);
    s.handle(Event::LabChecked(vec![report(&shadow[0], true), report(&shadow[1], false)]));
    assert_eq!(s.live(&shadow[0]), Some(TaskStatus::Passing));
    assert_eq!(s.live(&shadow[1]), Some(TaskStatus::Failing));
    s.handle(Event::CheckerStalled);
    assert_eq!(s.live(&shadow[2]), Some(TaskStatus::TooSlow), "still waited for when the checker gave up");
    assert_eq!(s.live(&shadow[0]), Some(TaskStatus::Passing));
}

#[test]
fn check_takes_only_its_own_answer_and_an_edit_drops_it() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    s.handle(Event::Check);
    let effects = s.effects();
    assert_eq!(effects, vec![Effect::Check { id: 1, task: "shadow-2.4".into() }]);
    s.handle(Event::Check);
    assert!(s.effects().is_empty(), "one check at a time");
    s.handle(Event::FilesChanged);
    assert_eq!(s.effects(), vec![Effect::Compile { lab: s.lab(), scene: s.task().task.scene.clone() }]);
    assert!(matches!(s.check(), Check::Idle), "a report of code since changed would mislead");
    s.handle(Event::Checked { id: 1, result: Ok(Box::new(report("shadow-2.4", true))) });
    assert!(matches!(s.check(), Check::Idle), "the answer to the dropped check is not taken");
    s.handle(Event::Check);
    assert_eq!(s.effects(), vec![Effect::Check { id: 2, task: "shadow-2.4".into() }]);
    s.handle(Event::Checked { id: 1, result: Ok(Box::new(report("shadow-2.4", true))) });
    assert!(matches!(s.check(), Check::Running { id: 2 }));
    s.handle(Event::Checked { id: 2, result: Ok(Box::new(report("shadow-2.4", false))) });
    assert!(matches!(s.report(), Some(Ok(r)) if !r.passed));
}

#[test]
fn another_lab_compiles_its_files_and_a_task_of_the_same_lab_does_not() {
    let mut s = session(Some("shadow-1.1"));
    s.effects();
    s.handle(Event::Inspect([10, 10]));
    s.handle(Event::Select("shadow-2.4".into()));
    let effects = s.effects();
    assert!(!effects.iter().any(|e| matches!(e, Effect::Compile { .. })), "{effects:?}");
    assert!(s.inspector().is_some(), "the same lab's pictures: the pixel stays pinned");
    s.handle(Event::Select("envmap-3.1".into()));
    let effects = s.effects();
    assert!(effects.contains(&Effect::Compile { lab: s.lab(), scene: s.task().task.scene.clone() }));
    assert_eq!(s.lab().name(), "envmap");
    assert_eq!(*s.shaders(), ShaderStatus::Loading);
    assert!(s.inspector().is_none());
    let envmap = s.task().scene.camera.clone();
    assert_eq!(s.camera().to_camera(&envmap).position, envmap.position, "the task's camera");
    let normalmap = Lab::from_name("normalmap").unwrap();
    s.handle(Event::SelectLab(normalmap));
    assert_eq!(s.task().task.id, "normalmap-4.1", "a lab opens on its first task");
    assert_eq!(
        s.labs().iter().map(|l| l.name()).collect::<Vec<_>>(),
        ["shadow", "envmap", "normalmap"],
        "the labs with tasks"
    );
}

#[test]
fn a_depth_map_task_opens_on_the_depth_map_and_the_inspector_says_why_it_reads_nothing_there() {
    let mut s = session(Some("shadow-1.1"));
    assert_eq!(s.switches().view, View::DepthMap, "its only output");
    s.effects();
    s.handle(Event::Inspect([5, 5]));
    let inspector = s.inspector().unwrap();
    assert!(matches!(&inspector.comparison, Some(Err(e)) if e.contains("light's picture")));
    assert!(!s.effects().iter().any(|e| matches!(e, Effect::Inspect { .. })), "nothing to ask");
    s.handle(Event::ShowView(View::Final));
    drawn(&mut s);
    let effects = s.effects();
    let effects = [effects, drawn(&mut s)].concat();
    assert!(
        effects
            .iter()
            .any(|e| matches!(e, Effect::Inspect { pixel: [5, 5], frame } if frame.request.view == View::Final)),
        "asked once the final image's pictures arrived: {effects:?}"
    );
}

#[test]
fn the_inspector_clamps_its_pixel_and_follows_a_new_resting_picture() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    s.handle(Event::Inspect([10_000, 3]));
    let effects = s.effects();
    assert!(matches!(effects.as_slice(), [Effect::Inspect { pixel: [479, 3], .. }]), "{effects:?}");
    s.handle(Event::Inspected { pixel: [479, 3], comparison: Err("read".into()) });
    assert!(s.inspector().unwrap().comparison.is_some());
    // The same pixel clicked again keeps its values while they are read anew.
    s.handle(Event::Inspect([479, 3]));
    assert!(s.inspector().unwrap().comparison.is_some());
    s.effects();
    s.handle(Event::Time(3.0));
    drawn(&mut s);
    let effects = drawn(&mut s);
    assert!(
        effects.iter().any(|e| matches!(e, Effect::Inspect { frame, .. } if frame.request.time == 3.0)),
        "{effects:?}"
    );
    // An answer for another pixel (one pinned before) is not taken.
    s.handle(Event::Inspect([1, 1]));
    s.handle(Event::Inspected { pixel: [479, 3], comparison: Err("old".into()) });
    assert!(s.inspector().unwrap().comparison.is_none());
    s.handle(Event::CloseInspector);
    assert!(s.inspector().is_none());
}

#[test]
fn check_jumps_to_a_view_with_its_camera_time_and_output_side_by_side() {
    let mut s = session(Some("shadow-2.4"));
    s.handle(Event::Compare(CompareMode::Difference));
    s.handle(Event::TogglePlay);
    let task = s.task().task.clone();
    let view = task.views.public.iter().find(|v| v.camera.is_some()).expect("a view with its own camera");
    s.handle(Event::JumpToView(view.name.clone()));
    assert_eq!(s.compare(), CompareMode::SideBySide);
    assert!(!s.playing(), "the view's time stands");
    assert!((s.time() - view.time.rem_euclid(TIME_RANGE)).abs() < 1e-9);
    let pose = view.camera.as_ref().unwrap();
    let camera = s.camera().to_camera(&s.scene().camera);
    assert_eq!(camera.position, pose.position);
    let effects = s.effects();
    let frame = renders(&effects)[0];
    assert_eq!(frame.request.camera.as_ref().map(|c| c.position), Some(pose.position));
    s.handle(Event::JumpToView("no such view".into()));
    assert_eq!(s.camera().to_camera(&s.scene().camera).position, pose.position, "an unknown view changes nothing");
}

#[test]
fn the_lab_keys_fly_turn_reset_play_and_switch() {
    let mut s = session(Some("shadow-2.4"));
    let start = s.camera().position;
    s.handle(Event::Fly { forward: 1.0, right: 0.0, up: 0.0, seconds: 0.05 });
    let moved = s.camera().position - start;
    assert!((moved.length() - FLY_SPEED * 0.05).abs() < 1e-9, "{moved}");
    s.handle(Event::Fly { forward: 1.0, right: 0.0, up: 0.0, seconds: 5.0 });
    assert!((s.camera().position - start).length() <= FLY_SPEED * (0.05 + MAX_TICK) + 1e-9, "a long frame is capped");
    s.handle(Event::Turn { dx: 100.0, dy: 0.0 });
    s.handle(Event::ResetCamera);
    assert_eq!(s.camera().position, start);
    let t = s.time();
    assert!(!s.handle_all([Event::Tick(0.05)]), "the clock alone asks for no frame at once");
    assert_eq!(s.time(), t, "paused");
    assert!(s.handle_all([Event::TogglePlay, Event::Tick(0.05)]));
    assert!((s.time() - t - 0.05).abs() < 1e-9);
    let pcf = s.switches().pcf;
    s.handle(Event::Toggle(Control::Pcf));
    assert_eq!(s.switches().pcf, !pcf);
    s.handle(Event::Toggle(Control::DepthMap));
    assert_eq!(s.switches().view, View::DepthMap);
}

#[test]
fn anisotropy_without_mipmaps_is_refused_with_a_notice_that_a_picture_clears() {
    let mut s = session(Some("envmap-3.3"));
    s.effects();
    let mipmaps = s.switches().sampling.mipmaps;
    if mipmaps {
        s.handle(Event::Toggle(Control::Mipmaps));
    }
    s.handle(Event::Toggle(Control::Anisotropy));
    assert_eq!(s.switches().sampling.anisotropy, 1);
    assert!(s.notice().is_some_and(|n| n.contains("mipmapping")), "{:?}", s.notice());
    drawn(&mut s);
    assert_eq!(s.notice(), None);
}

#[test]
fn a_stall_says_what_stalled_drops_the_check_and_draws_again() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    s.handle(Event::Check);
    s.effects();
    s.handle(Event::Stalled { doing: "rendering", seconds: 5.2 });
    assert!(s.stalled().is_some_and(|m| m.contains("5.2 s of rendering")), "{:?}", s.stalled());
    assert!(matches!(s.check(), Check::Idle));
    assert_eq!(renders(&s.effects()).len(), 1, "the new worker draws the picture again");
    s.handle(Event::Compiled(Ok(Duration::ZERO)));
    assert_eq!(s.stalled(), None, "a good compile clears it");
    s.handle(Event::DeviceLost("reset".into()));
    assert!(s.recovered().is_some_and(|m| m.contains("reset")));
}

#[test]
fn settled_means_the_latest_frame_and_its_difference_are_on_screen() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    assert!(!s.settled() && s.busy());
    let frame = s.frame();
    s.handle(Event::Drawn { frame, student: true, reference: false, whole: false });
    assert_eq!(s.on_screen(), None, "parts are not the whole pictures");
    s.handle(Event::Drawn { frame, student: true, reference: true, whole: true });
    assert!(!s.settled(), "the difference has not come");
    s.handle(Event::Difference { frame, flip_mean: 0.25 });
    assert!(s.settled() && !s.busy());
    assert_eq!(s.flip_mean(), Some(0.25));
    // A compare mode whose pictures are on screen draws nothing new; a resize does.
    s.handle(Event::Compare(CompareMode::Wipe));
    s.handle(Event::Wipe(0.25));
    assert!(renders(&s.effects()).is_empty());
    s.handle(Event::Resize([320, 240]));
    let effects = s.effects();
    let frame = renders(&effects)[0];
    assert_eq!((frame.request.width, frame.shown), (320, Shown::Split { at: 80 }));
}

#[test]
fn the_summary_says_what_the_session_shows() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    let summary = s.summary();
    assert_eq!((summary.lab.as_str(), summary.task.as_str()), ("shadow", "shadow-2.4"));
    assert!(summary.reports.is_empty() && !summary.checking && summary.inspection.is_none());
    let broken = shadelab_render::shader::Diagnostic {
        path: "shaders/shadow/shadow.wgsl".into(),
        line: 12,
        column: 3,
        stage: shadelab_render::shader::Stage::Parse,
        message: "expected expression".into(),
        rendered: String::new(),
    };
    s.handle(Event::Compiled(Err(vec![broken])));
    let summary = s.summary();
    assert_eq!(
        summary.diagnostics,
        vec![Mark { path: "shaders/shadow/shadow.wgsl".into(), line: 12, message: "expected expression".into() }]
    );
    let shadow: Vec<String> = s.tasks().iter().filter(|t| t.lab() == s.lab()).map(|t| t.task.id.clone()).collect();
    assert!(summary.reports.iter().all(|(_, v)| v == "error") && summary.reports.len() == shadow.len());
    s.handle(Event::Compiled(Ok(Duration::ZERO)));
    s.effects();
    drawn(&mut s);
    assert!(s.summary().checking && s.summary().reports.is_empty(), "judging, so no verdict yet");
    s.handle(Event::LabChecked(vec![report(&shadow[0], true), report(&shadow[1], false)]));
    let summary = s.summary();
    assert_eq!(summary.reports, vec![(shadow[0].clone(), "pass".into()), (shadow[1].clone(), "fail".into())]);
    assert!(summary.checking, "the lab's other tasks are still being judged");
    s.handle(Event::Check);
    assert!(s.summary().diagnosing);
}

#[test]
fn a_parameter_draws_both_pictures_with_it_until_reset_or_another_lab() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    drawn(&mut s);
    assert_eq!(s.parameter(Parameter::ShadowBias), Some(0.001), "the scene's own value");
    s.handle(Event::Tune(Parameter::ShadowBias, 2e-5));
    s.handle(Event::Tune(Parameter::ShadowMapSize, 300.0));
    let effects = drawn(&mut s);
    let request = &renders(&effects)[0].request;
    assert_eq!(request.tuning.get(Parameter::ShadowBias), Some(2e-5), "one request for both renderers");
    assert_eq!(request.tuning.get(Parameter::ShadowMapSize), Some(256.0), "the nearest size there is");
    assert_eq!(s.parameter(Parameter::ShadowMapSize), Some(256.0));
    s.handle(Event::Tune(Parameter::ShadowBias, f64::NAN));
    assert_eq!(s.parameter(Parameter::ShadowBias), Some(2e-5), "not a number is not taken");

    s.handle(Event::Select("shadow-2.5".into()));
    let effects = drawn(&mut s);
    assert_eq!(renders(&effects)[0].request.tuning, s.tuning().clone(), "another task of the lab keeps them");
    assert!(!s.tuning().is_empty());
    s.handle(Event::ResetParameters);
    let effects = drawn(&mut s);
    assert!(renders(&effects)[0].request.tuning.is_empty(), "reset: the scene's own values");

    s.handle(Event::Tune(Parameter::LightHeight, 8.0));
    s.handle(Event::JumpToView("lab camera, light at 100 degrees".into()));
    assert!(s.tuning().is_empty(), "a manifest's view is shown as it is judged");
    s.handle(Event::Tune(Parameter::LightHeight, 8.0));
    s.handle(Event::SelectLab(Lab::from_name("envmap").unwrap()));
    assert!(s.tuning().is_empty(), "another lab starts from its own values");
    s.handle(Event::Tune(Parameter::ShadowBias, 0.01));
    assert!(s.tuning().is_empty(), "a parameter the lab does not list is not taken");
}

#[test]
fn measuring_asks_for_the_picture_the_camera_rests_on_and_takes_only_its_answer() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    drawn(&mut s);
    s.handle(Event::Measure(true));
    let effects = s.effects();
    let [Effect::Measure(frame)] = &effects[..] else { panic!("{effects:?}") };
    assert_eq!(frame.id, s.frame(), "the picture on screen");
    s.handle(Event::Tune(Parameter::ShadowBias, 2e-5));
    let effects = s.effects();
    let moved = renders(&effects)[0].id;
    assert!(!effects.iter().any(|e| matches!(e, Effect::Measure(_))), "not before its picture is drawn");
    let first = frame.id;
    s.handle(Event::Measured { frame: first, result: Err("the first".into()) });
    assert!(matches!(s.measurement(), Some((f, _, true)) if f == first), "of the picture still on screen");
    let effects = drawn(&mut s);
    assert!(matches!(s.measurement(), Some((_, _, false))), "then of the picture before");
    let [Effect::Measure(asked)] = &effects[..] else { panic!("{effects:?}") };
    assert_eq!(asked.id, moved);
    s.handle(Event::Measured { frame: first, result: Err("late".into()) });
    assert!(matches!(s.measurement(), Some((_, Err(e), _)) if e == "the first"), "a late answer is not taken");
    assert_eq!(asked.request.tuning.get(Parameter::ShadowBias), Some(2e-5), "with the parameters drawn");
    s.handle(Event::Measured { frame: moved, result: Err("no rays".into()) });
    assert!(matches!(s.measurement(), Some((f, Err(_), true)) if f == moved), "the picture on screen's");
    s.handle(Event::SelectLab(Lab::from_name("envmap").unwrap()));
    assert!(s.measurement().is_none(), "another lab's pictures are not these");
    s.effects();
    let effects = drawn(&mut s);
    let [Effect::Measure(textured)] = &effects[..] else { panic!("a lab with a texture is measured too: {effects:?}") };
    assert_eq!((textured.id, textured.scene.as_str()), (s.frame(), "scenes/envmap.json"));
    assert_eq!(Truth::of(s.lab()), Some(Truth::Supersampled), "against its picture supersampled");
    assert_eq!(Truth::of(Lab::from_name("shadow").unwrap()), Some(Truth::Visibility));
}

#[test]
fn a_saved_view_brings_back_the_camera_the_time_and_the_parameters_of_its_lab() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    s.handle(Event::Turn { dx: 40.0, dy: -10.0 });
    s.handle(Event::Time(3.0));
    s.handle(Event::Tune(Parameter::ShadowBias, 0.002));
    s.handle(Event::SaveView);
    let saved = (s.camera().clone(), s.time(), s.tuning().clone());
    s.handle(Event::Fly { forward: 1.0, right: 0.0, up: 0.0, seconds: 0.05 });
    s.handle(Event::Time(1.0));
    s.handle(Event::ResetParameters);
    assert_ne!(s.camera().position, saved.0.position);
    s.effects();
    s.handle(Event::RestoreView(0));
    assert_eq!((s.camera().clone(), s.time(), s.tuning().clone()), saved);
    let effects = drawn(&mut s);
    assert_eq!(renders(&effects)[0].request.time, 3.0, "drawn anew from there");
    assert_eq!(s.saved_views().next().unwrap().name, "view 1 (t = 3.00 s)");
    s.handle(Event::SelectLab(Lab::from_name("envmap").unwrap()));
    assert_eq!(s.saved_views().count(), 0, "another lab's scene has its own views");
    s.handle(Event::RestoreView(0));
    assert_eq!(s.tuning(), &Tuning::default(), "a view of another lab is not restored");
}

#[test]
fn the_anisotropy_parameter_is_the_switches_level_and_needs_mipmaps() {
    let mut s = session(Some("envmap-3.3"));
    s.effects();
    drawn(&mut s);
    assert_eq!(s.parameter(Parameter::Anisotropy), Some(1.0));
    s.handle(Event::Tune(Parameter::Anisotropy, 4.0));
    assert!(s.notice().is_some(), "refused without mipmaps, and said why");
    assert_eq!(s.parameter(Parameter::Anisotropy), Some(1.0));
    s.handle(Event::Toggle(Control::Mipmaps));
    s.handle(Event::Tune(Parameter::Anisotropy, 5.0));
    assert_eq!(s.parameter(Parameter::Anisotropy), Some(4.0), "the nearest level there is");
    assert!(s.switches().is_on(Control::Anisotropy), "the I switch shows it on");
    assert!(s.tuned());
    let effects = drawn(&mut s);
    assert_eq!(renders(&effects)[0].request.sampling.map(|s| s.anisotropy), Some(4), "both pictures at 4");
    s.handle(Event::ResetParameters);
    assert_eq!(s.parameter(Parameter::Anisotropy), Some(1.0), "the scene's own");
    assert!(!s.tuned());
    assert!(s.switches().sampling.mipmaps, "reset leaves the M switch as it is");
}

#[test]
fn the_shadow_filter_is_pcf_on_or_off_and_the_kernel_it_runs() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    drawn(&mut s);
    let own = s.switches().pcf;
    let expected = |pcf: bool| if pcf { 2.0 } else { 0.0 };
    assert_eq!(s.parameter(Parameter::ShadowFilter), Some(expected(own)), "the scene's: hard, or the lab's 3x3");
    s.handle(Event::Tune(Parameter::ShadowFilter, 3.0));
    assert!(s.switches().pcf, "a kernel turns P on");
    assert_eq!(s.parameter(Parameter::ShadowFilter), Some(3.0));
    let effects = drawn(&mut s);
    let request = &renders(&effects)[0].request;
    assert_eq!((request.pcf, request.tuning.get(Parameter::ShadowFilter)), (Some(true), Some(3.0)), "both at 5x5");
    s.handle(Event::Toggle(Control::Pcf));
    assert_eq!(s.parameter(Parameter::ShadowFilter), Some(0.0), "P off is hard compare");
    s.handle(Event::Toggle(Control::Pcf));
    assert_eq!(s.parameter(Parameter::ShadowFilter), Some(3.0), "and on again the kernel chosen");
    s.handle(Event::Tune(Parameter::ShadowFilter, 0.0));
    assert!(!s.switches().pcf, "hard compare turns P off");
    s.handle(Event::Tune(Parameter::ShadowFilter, 4.0));
    s.handle(Event::ResetParameters);
    assert_eq!((s.switches().pcf, s.parameter(Parameter::ShadowFilter)), (own, Some(expected(own))), "the lab's");
}

#[test]
fn saved_views_are_kept_for_the_next_run_and_read_back_as_saved() {
    let mut s = session(Some("shadow-2.4"));
    s.effects();
    s.handle(Event::Turn { dx: 40.0, dy: -10.0 });
    s.handle(Event::Time(3.0));
    s.handle(Event::Tune(Parameter::ShadowFilter, 4.0));
    s.handle(Event::Tune(Parameter::ShadowBias, 0.002));
    s.handle(Event::SaveView);
    let effects = s.effects();
    let kept = effects.iter().find_map(|e| if let Effect::KeepViews(json) = e { Some(json.clone()) } else { None });
    let kept = kept.expect("a saved view is kept");

    let mut next = session(Some("shadow-2.4"));
    next.effects();
    next.handle(Event::ViewsKept(crate::views_from_json(&kept)));
    let (a, b) = (s.saved_views().next().unwrap(), next.saved_views().next().expect("read back"));
    assert_eq!(
        (a.name.as_str(), a.time, &a.tuning, a.sampling, a.pcf),
        (b.name.as_str(), b.time, &b.tuning, b.sampling, b.pcf)
    );
    assert!((a.camera.position - b.camera.position).length() < 1e-12 && a.camera.yaw == b.camera.yaw);
    next.handle(Event::RestoreView(0));
    assert_eq!(next.parameter(Parameter::ShadowFilter), Some(4.0), "with its filter");

    // Another version's lab is left out; a file that is no list of views is refused, saying so.
    let other = kept.replacen("\"shadow\"", "\"raytracing\"", 1);
    assert_eq!(crate::views_from_json(&other).map(|v| v.len()), Ok(0));
    next.handle(Event::ViewsKept(crate::views_from_json("{ not json")));
    assert!(next.notice().is_some_and(|n| n.contains("saved views cannot be read")), "{:?}", next.notice());
}
