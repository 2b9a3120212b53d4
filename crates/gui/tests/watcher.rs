//! The file watcher. Its rule ([`watcher::Settle`]) driven with a clock of the test's own, so
//! "5 ms apart" means 5 ms whatever the machine's speed: a burst of 20 saves and one write
//! split by a pause each end in exactly one reload, of the latest, whole content, at a quiet
//! time and a settle time after the last event. And the watcher against real files: a write
//! in place, a temporary file renamed over the original, delete and re-create, a burst and a
//! split write each end in a reload of the latest content, which compiles.

use shadelab::watcher::{self, DEBOUNCE, SETTLE, Settle};
use shadelab_render::Lab;
use shadelab_render::workspace_root;
use std::io::Write;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Milliseconds after the start of a simulated timeline.
type Ms = f64;

fn ms(d: Duration) -> Ms {
    d.as_secs_f64() * 1e3
}

/// The folder's content, as a key, over a simulated timeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Content {
    /// What the folder held when watching began.
    Original,
    /// The nth version the test wrote; `Half` the first half of a file being written.
    Version(u32),
    Half,
    /// A file deleted, not yet written again.
    Missing,
}

impl Content {
    fn key(self) -> u64 {
        match self {
            Content::Original => 0,
            Content::Version(n) => 1 + u64::from(n),
            Content::Half => u64::MAX - 1,
            Content::Missing => u64::MAX,
        }
    }

    fn from_key(key: u64) -> Self {
        match key {
            0 => Content::Original,
            u64::MAX => Content::Missing,
            k if k == u64::MAX - 1 => Content::Half,
            k => Content::Version((k - 1) as u32),
        }
    }
}

/// Runs the rule as the watcher's thread does, on a simulated timeline: each of `events` (ms)
/// is told at its time, and the rule looks after every event and at each of its deadlines,
/// reading the content the last of `writes` (ms, content) at or before then left. Returns the
/// reloads, when and of what.
fn simulate(events: &[Ms], writes: &[(Ms, Content)]) -> Vec<(Ms, Content)> {
    let start = Instant::now();
    let at = |t: Ms| start + Duration::from_secs_f64(t / 1e3);
    let since = |i: Instant| ms(i - start);
    let content = |t: Ms| writes.iter().rev().find(|(w, _)| *w <= t).map_or(Content::Original, |(_, c)| *c);
    let mut settle = Settle::new(Content::Original.key());
    let mut events = events.iter().copied().peekable();
    let mut reloads = Vec::new();
    loop {
        let deadline = settle.deadline().map(since);
        let now = match (events.peek().copied(), deadline) {
            (None, None) => return reloads,
            // A deadline at an event's time comes first, as the thread's wait times out.
            (Some(event), Some(deadline)) if deadline <= event => deadline,
            (None, Some(deadline)) => deadline,
            (Some(event), _) => {
                events.next();
                settle.event(at(event));
                event
            }
        };
        if settle.poll(at(now), || content(now).key()) {
            let key = content(now).key();
            reloads.push((now, Content::from_key(key)));
        }
        assert!(reloads.len() < 100 && now < 10_000.0, "the rule never rests");
    }
}

/// Whether two times of the simulation are the same to within a microsecond (Instant's
/// arithmetic rounds to nanoseconds).
fn same_time(a: Ms, b: Ms) -> bool {
    (a - b).abs() < 1e-3
}

#[test]
fn one_save_is_reloaded_a_quiet_time_and_a_settle_time_after_its_last_event() {
    // An editor's save raises a few events within a millisecond.
    let reloads = simulate(&[0.0, 0.3, 0.6], &[(0.0, Content::Version(1))]);
    assert_eq!(reloads.len(), 1, "{reloads:?}");
    assert_eq!(reloads[0].1, Content::Version(1));
    assert!(same_time(reloads[0].0, 0.6 + ms(DEBOUNCE) + ms(SETTLE)), "{reloads:?}");
}

#[test]
fn twenty_saves_5_ms_apart_end_in_one_reload_of_the_last() {
    let times: Vec<Ms> = (0..20).map(|i| f64::from(i) * 5.0).collect();
    let writes: Vec<(Ms, Content)> = times.iter().zip(1..).map(|(t, n)| (*t, Content::Version(n))).collect();
    let reloads = simulate(&times, &writes);
    assert_eq!(reloads.len(), 1, "{reloads:?}");
    assert_eq!(reloads[0].1, Content::Version(20));
    assert!(same_time(reloads[0].0, 95.0 + ms(DEBOUNCE) + ms(SETTLE)), "{reloads:?}");
}

/// Half a file, a pause (an editor flushing in pieces, a slow disk), then the rest: within the
/// quiet time and settle time the half is never reloaded; a pause past both is two saves.
#[test]
fn a_write_split_by_a_pause_is_reloaded_whole() {
    let split = |pause: Ms| simulate(&[0.0, pause], &[(0.0, Content::Half), (pause, Content::Version(1))]);
    for pause in [ms(DEBOUNCE) / 3.0, ms(DEBOUNCE) - 0.1, ms(DEBOUNCE) + ms(SETTLE) - 0.1] {
        let reloads = split(pause);
        assert_eq!(
            reloads.iter().map(|r| r.1).collect::<Vec<_>>(),
            [Content::Version(1)],
            "a pause of {pause} ms: {reloads:?}"
        );
    }
    let pause = ms(DEBOUNCE) + ms(SETTLE) + 5.0;
    let reloads = split(pause);
    assert_eq!(reloads.iter().map(|r| r.1).collect::<Vec<_>>(), [Content::Half, Content::Version(1)], "{reloads:?}");
}

/// The content read at the end of the quiet time changed before the settle time was over,
/// its event still on its way: not reloaded until it stays the same for the settle time.
#[test]
fn content_that_changes_while_it_settles_is_reloaded_once_it_stays() {
    let change = ms(DEBOUNCE) + ms(SETTLE) / 2.0;
    let reloads = simulate(&[0.0], &[(0.0, Content::Version(1)), (change, Content::Version(2))]);
    assert_eq!(reloads.iter().map(|r| r.1).collect::<Vec<_>>(), [Content::Version(2)], "{reloads:?}");
    assert!(same_time(reloads[0].0, ms(DEBOUNCE) + 2.0 * ms(SETTLE)), "{reloads:?}");
}

/// A save of the same content, or a file deleted and written again the same, costs no reload.
#[test]
fn content_that_did_not_change_is_not_reloaded() {
    assert_eq!(simulate(&[0.0, 0.5], &[(0.0, Content::Original)]), []);
    assert_eq!(simulate(&[0.0, 2.0], &[(0.0, Content::Missing), (2.0, Content::Original)]), []);
    // After a reload, the same content saved again is not reloaded a second time.
    let reloads = simulate(&[0.0, 100.0], &[(0.0, Content::Version(1))]);
    assert_eq!(reloads.iter().map(|r| r.1).collect::<Vec<_>>(), [Content::Version(1)], "{reloads:?}");
}

/// Real files, real events: each kind of save ends in a reload of its latest content, which
/// compiles. How many reloads each took depends on how fast the machine wrote (the rule's
/// tests above judge that), so it is printed, not judged; the order is: each case waits for its
/// own latest content, which no earlier case wrote.
#[test]
fn every_kind_of_save_ends_in_a_reload_of_the_latest_content() {
    let scratch = tempfile::tempdir().unwrap();
    let root = scratch.path().to_owned();
    std::fs::create_dir_all(root.join("shadow")).unwrap();
    for name in shadow_lab().files() {
        std::fs::copy(workspace_root().join("shaders/shadow").join(name), root.join("shadow").join(name)).unwrap();
    }
    let file = root.join("shadow/shadow.wgsl");
    let original = std::fs::read_to_string(&file).unwrap();
    // What each reload sees, read when it happens, as the render worker reads it.
    let seen: Arc<Mutex<Vec<String>>> = Arc::default();
    let log = Arc::clone(&seen);
    let watched = file.clone();
    let _watcher = watcher::watch(&root, move || {
        log.lock().unwrap().push(std::fs::read_to_string(&watched).unwrap_or_default());
    })
    .unwrap();

    let compiles = || shadow_lab().check(&shadow_lab().load(&root).unwrap()).is_ok();
    let mut version = 0;
    let mut next = || {
        version += 1;
        format!("{original}\n// save {version}\n")
    };
    let mut from = 0;
    // Waits for the reload of `latest`, which only this case wrote.
    let mut reloaded = |what: &str, latest: &str| {
        let started = Instant::now();
        while !seen.lock().unwrap()[from..].iter().any(|t| t == latest) {
            assert!(started.elapsed() < Duration::from_secs(10), "{what}: no reload of the latest content");
            std::thread::sleep(Duration::from_millis(5));
        }
        let reloads = seen.lock().unwrap().len() - from;
        println!("{what}: {reloads} reload(s)");
        from += reloads;
        assert!(compiles(), "{what}");
    };

    let text = next();
    std::fs::write(&file, &text).unwrap();
    reloaded("in place", &text);

    let text = next();
    let temp = root.join("shadow/.shadow.wgsl.swp");
    std::fs::write(&temp, &text).unwrap();
    std::fs::rename(&temp, &file).unwrap();
    reloaded("temporary file renamed over it", &text);

    std::fs::remove_file(&file).unwrap();
    let text = next();
    std::fs::write(&file, &text).unwrap();
    reloaded("deleted and written again", &text);

    let mut text = String::new();
    for _ in 0..20 {
        text = next();
        std::fs::write(&file, &text).unwrap();
    }
    reloaded("20 saves in a row", &text);

    let text = next();
    let (first, rest) = text.split_at(text.len() / 2);
    let mut f = std::fs::File::create(&file).unwrap();
    f.write_all(first.as_bytes()).unwrap();
    f.flush().unwrap();
    f.write_all(rest.as_bytes()).unwrap();
    drop(f);
    reloaded("one write in two pieces", &text);
}

/// The shadow lab, which these tests exercise.
fn shadow_lab() -> Lab {
    Lab::from_name("shadow").expect("the shadow lab is registered")
}
