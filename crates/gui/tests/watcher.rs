//! The file watcher against real files: a write in place, a temporary file renamed over the
//! original (vim, VS Code), delete and re-create, a burst of 20 saves, and one write split by
//! a pause each end in exactly one reload, and that reload reads the latest, whole content,
//! which compiles.

use shadelab::watcher;
use shadelab_render::Lab;
use shadelab_render::workspace_root;
use std::io::Write;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[test]
fn every_kind_of_save_ends_in_one_reload_of_the_latest_content() {
    let root = std::env::temp_dir().join(format!("shadelab-watch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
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
    std::thread::sleep(Duration::from_millis(200));

    let compiles = || shadow_lab().check(&shadow_lab().load(&root).unwrap()).is_ok();
    let mut version = 0;
    let mut next = || {
        version += 1;
        format!("{original}\n// save {version}\n")
    };
    // Waits for the reload a save causes, then for as long again as it could take to be
    // followed by a second one, and checks there was exactly one, of `latest`.
    let settle = |what: &str, latest: &str| {
        let before = seen.lock().unwrap().len();
        let started = Instant::now();
        while seen.lock().unwrap().len() == before {
            assert!(started.elapsed() < Duration::from_secs(10), "{what}: no reload");
            std::thread::sleep(Duration::from_millis(10));
        }
        std::thread::sleep(watcher::DEBOUNCE * 4);
        let reloads = seen.lock().unwrap();
        let these = &reloads[before..];
        assert_eq!(
            these.len(),
            1,
            "{what}: {} reloads: {:?}",
            these.len(),
            these.iter().map(|t| t.len()).collect::<Vec<_>>()
        );
        assert_eq!(these[0], latest, "{what}: the reload read other content");
        assert!(compiles(), "{what}");
    };
    // Each case starts from quiet (the previous `settle` waited out its debounce), so a reload
    // cannot be counted for the wrong case.
    let text = next();
    std::fs::write(&file, &text).unwrap();
    settle("in place", &text);

    let text = next();
    let temp = root.join("shadow/.shadow.wgsl.swp");
    std::fs::write(&temp, &text).unwrap();
    std::fs::rename(&temp, &file).unwrap();
    settle("temporary file renamed over it", &text);

    std::fs::remove_file(&file).unwrap();
    std::thread::sleep(Duration::from_millis(20));
    let text = next();
    std::fs::write(&file, &text).unwrap();
    settle("deleted and written again", &text);

    let mut text = String::new();
    for _ in 0..20 {
        text = next();
        std::fs::write(&file, &text).unwrap();
        std::thread::sleep(Duration::from_millis(5));
    }
    settle("20 saves 5 ms apart", &text);

    // Half the file, a pause of a third of the debounce (an editor flushing in pieces, a slow
    // disk), then the rest: the half-written file is never reloaded.
    let text = next();
    let (first, rest) = text.split_at(text.len() / 2);
    let mut f = std::fs::File::create(&file).unwrap();
    f.write_all(first.as_bytes()).unwrap();
    f.flush().unwrap();
    std::thread::sleep(watcher::DEBOUNCE / 3);
    f.write_all(rest.as_bytes()).unwrap();
    drop(f);
    settle("one write split by a pause", &text);

    println!("{} reloads in all", seen.lock().unwrap().len());
    let _ = std::fs::remove_dir_all(&root);
}

/// The shadow lab, which these tests exercise.
fn shadow_lab() -> Lab {
    Lab::from_name("shadow").expect("the shadow lab is registered")
}
