//! The page's driver on a real device (lavapipe) with a store in memory: what the page does
//! between the student's keystrokes and the pictures, and what it keeps for the next visit.

use shadelab_effects::Difference;
use shadelab_effects::polled::{self, Polled, Store};
use shadelab_grade::archive;
use shadelab_grade::bundle::Bundle;
use shadelab_render::{CompareMode, Gpu, Lab, wgpu, workspace_root};
use shadelab_workbench::{Event, SETTLE, Session, ShaderStatus, TaskStatus};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A store in memory that logs what it was asked, and may refuse to keep anything.
#[derive(Clone, Default)]
struct Memory {
    kept: Arc<Mutex<HashMap<String, String>>>,
    log: Arc<Mutex<Vec<String>>>,
    refuse: bool,
}

impl Store for Memory {
    fn load(&self, key: &str) -> Option<String> {
        self.kept.lock().unwrap().get(key).cloned()
    }

    fn save(&self, key: &str, text: &str) -> bool {
        self.log.lock().unwrap().push(format!("save {key}"));
        if !self.refuse {
            self.kept.lock().unwrap().insert(key.to_owned(), text.to_owned());
        }
        !self.refuse
    }

    fn remove(&self, key: &str) {
        self.log.lock().unwrap().push(format!("remove {key}"));
        self.kept.lock().unwrap().remove(key);
    }
}

fn shadow() -> Lab {
    Lab::from_name("shadow").unwrap()
}

/// The page on the shadow lab's first task, its first effects carried out.
fn open(store: &Memory) -> (Polled<Memory>, Session) {
    let out = tempfile::tempdir().unwrap();
    shadelab_grade::bundle::write(&workspace_root(), out.path()).unwrap();
    let bundle = Bundle::read(out.path()).unwrap();
    let tasks = bundle.tasks().unwrap();
    let first = tasks.iter().find(|t| t.lab() == shadow()).map(|t| t.task.id.clone());
    let mut session = Session::new(tasks, first.as_deref(), CompareMode::SideBySide).unwrap();
    let gpu = Gpu::headless().expect("a device (lavapipe)");
    let tasks = session.tasks().to_vec();
    let mut polled = Polled::new(bundle, store.clone(), gpu, tasks, session.lab(), || {}).unwrap();
    polled.carry_out(&mut session);
    (polled, session)
}

/// One frame of the page: the news handed to the session, its effects carried out, and the
/// GPU's work done (as the browser's compositor would have it done by the next frame).
fn frame(polled: &mut Polled<Memory>, session: &mut Session) -> Option<Difference> {
    frame_with(polled, session, |_| {})
}

/// A frame whose UI does `input` (as the editor does a keystroke) after the news is taken.
fn frame_with(
    polled: &mut Polled<Memory>,
    session: &mut Session,
    input: impl FnOnce(&mut Polled<Memory>),
) -> Option<Difference> {
    let mut events = polled.poll();
    input(polled);
    events.extend(polled.typed());
    session.handle_all(events);
    polled.carry_out(session);
    let difference = polled.update_difference(session);
    polled.gpu().device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    difference
}

/// How a test runs the page's frames.
#[derive(Clone, Copy)]
enum Frames {
    /// One after another, as input keeps a page running.
    Always,
    /// Only when the page asks for one ([`Polled::wake_in`]), as a browser runs them when
    /// nothing else wakes the page: the page asking for none first is a failure, since it
    /// would sleep with work left.
    AsAsked,
}

/// Frames until `done`, for at most two minutes.
fn until(
    polled: &mut Polled<Memory>,
    session: &mut Session,
    what: &str,
    frames: Frames,
    done: impl Fn(&Polled<Memory>, &Session) -> bool,
) {
    let started = Instant::now();
    while !done(polled, session) {
        assert!(started.elapsed() < Duration::from_secs(120), "{what}: not within two minutes");
        let after = match frames {
            Frames::Always => Duration::from_millis(5),
            Frames::AsAsked => {
                polled.wake_in().unwrap_or_else(|| panic!("{what}: the page asked for no frame before it"))
            }
        };
        std::thread::sleep(after);
        frame(polled, session);
    }
}

/// Types `text` over the open lab's file `name`, as the editor does.
fn type_over(polled: &mut Polled<Memory>, name: &str, text: &str) {
    let files = polled.files_mut();
    assert!(files.replace(name, text), "{name} is one of the lab's files");
    files.edited();
}

#[test]
fn an_edit_is_compiled_at_once_after_a_pause_or_once_it_rests_drawn_and_then_judged_live() {
    let store = Memory::default();
    let (mut polled, mut session) = open(&store);
    let first = polled.progress();
    assert_eq!((first.compiles, first.drawn_compile), (1, 1), "the handout compiled and drawn");
    assert!(polled.pictures().iter().all(Option::is_some), "both pictures are drawn");

    // The reference's code typed in, file by file, a frame each. The first key after the
    // pause is compiled and drawn in the frame that made it; the keys behind it, typed while
    // its pictures are being drawn, once those are shown or the text has rested, and the last
    // of them before the text settles.
    let solution = |name: &str| std::fs::read_to_string(workspace_root().join("solutions/shadow").join(name)).unwrap();
    let (first_file, others) = shadow().files().split_first().unwrap();
    assert!(polled.files().settled());
    frame_with(&mut polled, &mut session, |p| type_over(p, first_file, &solution(first_file)));
    let typed = polled.progress();
    assert_eq!((typed.compiles, typed.drawn_compile), (2, 2), "an edit after a pause is drawn in its own frame");
    for name in others {
        frame_with(&mut polled, &mut session, |p| type_over(p, name, &solution(name)));
    }
    until(&mut polled, &mut session, "the text settled", Frames::AsAsked, |p, _| p.files().settled());
    assert!(polled.progress().compiles > 2, "the keys behind the first compiled once they waited");
    let drawn = polled.progress();
    assert_eq!(drawn.drawn_compile, drawn.compiles, "the edit is drawn with its compile");
    assert!(matches!(session.shaders(), ShaderStatus::Good { .. }), "{:?}", session.shaders());

    // The first frame of new code was noted while the GPU drew it, and the note taken away
    // when the GPU said it was done.
    until(&mut polled, &mut session, "the draw on the canvas", Frames::AsAsked, |p, _| {
        p.progress().shown >= p.progress().draws
    });
    let log = store.log.lock().unwrap().clone();
    let noted = log.iter().position(|l| *l == format!("save {}", polled::DRAWING)).expect("the first frame noted");
    assert!(log[noted..].contains(&format!("remove {}", polled::DRAWING)), "{log:?}");
    assert_eq!(store.load(polled::DRAWING), None);

    // The live verdicts: every task of the lab passes with the reference's code.
    let tasks: Vec<String> =
        session.tasks().iter().filter(|t| t.lab() == shadow()).map(|t| t.task.id.clone()).collect();
    let judged = |s: &Session| tasks.iter().all(|t| !matches!(s.live(t), None | Some(TaskStatus::Checking)));
    until(&mut polled, &mut session, "the live verdicts", Frames::AsAsked, |_, s| judged(s));
    for task in &tasks {
        assert_eq!(session.live(task), Some(TaskStatus::Passing), "{task}");
    }

    // The last key of a word: the key before it made code that does not compile, which draws
    // nothing, so the pictures on screen are of the code before and the key is compiled and
    // drawn in its own frame, without waiting for the rest.
    until(&mut polled, &mut session, "the pictures shown", Frames::AsAsked, |p, _| {
        p.progress().shown >= p.progress().draws
    });
    let handout = std::fs::read_to_string(workspace_root().join("shaders/shadow").join(first_file)).unwrap();
    let half_typed = format!("{handout}\nfn half_typed(");
    let before = polled.progress();
    let started = Instant::now();
    frame_with(&mut polled, &mut session, |p| type_over(p, first_file, &half_typed));
    let failed = polled.progress();
    assert_eq!(failed.compiles, before.compiles + 1, "compiled at once after the pause");
    assert!(failed.drawn_compile < failed.compiles, "code that does not compile draws nothing");
    // The next key must come before the text settles, or it would be compiled at once as the
    // first after a pause, whatever the pictures.
    assert!(started.elapsed() < SETTLE / 2, "a frame took {:?}: too slow to type a word here", started.elapsed());
    frame_with(&mut polled, &mut session, |p| type_over(p, first_file, &handout));
    let last = polled.progress();
    assert_eq!(
        (last.compiles, last.drawn_compile),
        (failed.compiles + 1, failed.compiles + 1),
        "drawn in its own frame"
    );
}

#[test]
fn code_whose_first_frame_never_finished_is_not_drawn_until_it_changes() {
    let store = Memory::default();
    let key = open(&store).0.files().key();
    // The page was closed (or lost its device) with that code's first frame on the GPU.
    let stalled = Memory::default();
    stalled.kept.lock().unwrap().insert(polled::DRAWING.into(), key);
    let (mut polled, mut session) = open(&stalled);
    assert!(polled.abandoned());
    assert_eq!(polled.progress().compiles, 0, "the stalled code is not compiled");
    assert!(polled.pictures()[0].is_none() && polled.pictures()[1].is_some(), "only the reference is drawn");

    let name = shadow().files()[0];
    let text = format!("// changed\n{}", polled.files().text(name).unwrap());
    frame_with(&mut polled, &mut session, |p| type_over(p, name, &text));
    assert_eq!(polled.progress().compiles, 1, "the changed code compiled at once");
    until(&mut polled, &mut session, "its pictures", Frames::Always, |p, _| p.pictures().iter().all(Option::is_some));
    assert!(!polled.abandoned());
}

#[test]
fn an_upload_is_kept_and_a_download_holds_every_labs_files() {
    let store = Memory::default();
    let (mut polled, _session) = open(&store);
    let (lab, name) = (shadow(), shadow().files()[0]);
    let upload = archive::pack(&[(lab, name.to_owned(), "// uploaded\n".to_owned())]);
    let unpacked = archive::unpack("mine.zip", &upload).unwrap();
    let notice = polled.take("mine.zip", &unpacked);
    assert_eq!(notice, "mine.zip: 1 file(s) taken");
    assert_eq!(store.load(&polled::file_key(lab, name)).as_deref(), Some("// uploaded\n"), "kept");
    assert_eq!(polled.files().text(name), Some("// uploaded\n"), "in the editor");

    let submission = polled.submission();
    let every: usize = polled.bundle().labs().iter().map(|l| l.files().len()).sum();
    assert_eq!(submission.len(), every, "every lab's files");
    assert!(submission.contains(&(lab, name.to_owned(), "// uploaded\n".to_owned())));

    let refusing = Memory { refuse: true, ..Memory::default() };
    let (mut polled, _session) = open(&refusing);
    let notice = polled.take("mine.zip", &unpacked);
    assert!(notice.ends_with("the browser would not keep them (its storage is full or off)"), "{notice}");
}

#[test]
fn the_difference_is_of_the_latest_draw_and_only_while_shown() {
    let store = Memory::default();
    let (mut polled, mut session) = open(&store);
    session.handle(Event::Compare(CompareMode::Difference));
    let started = Instant::now();
    let mut arrived = Vec::new();
    while arrived.is_empty() || polled.wake_in().is_some() {
        assert!(started.elapsed() < Duration::from_secs(120), "the difference: not within two minutes");
        arrived.extend(frame(&mut polled, &mut session).map(|d| d.frame));
    }
    assert_eq!(arrived.last(), Some(&polled.progress().draws), "the last difference is of the latest draw");
    assert!(session.flip_mean().is_some(), "the session has its FLIP mean");

    // Another picture (a new time) while the difference is not shown: none is read back.
    session.handle(Event::Compare(CompareMode::SideBySide));
    session.handle(Event::Time(session.time() + 0.5));
    let draws = polled.progress().draws;
    until(&mut polled, &mut session, "the new draw", Frames::Always, |p, _| p.progress().draws > draws);
    // The frame after a draw is asked for: it asks for the GPU's word of the draw, which would
    // otherwise never come (on WebGPU nothing else wakes the page for it).
    assert!(polled.wake_in().is_some(), "the frame after a draw is asked for");
    for _ in 0..3 {
        assert!(frame(&mut polled, &mut session).is_none(), "no difference computed while it is not shown");
    }
    assert_eq!(polled.wake_in(), None, "and none is waited for");
}
