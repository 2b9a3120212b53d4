//! The file watcher against real files: writes in place, temp-file-and-rename saves (vim, VS
//! Code), delete and re-create, and a burst of 20 saves all end in a reload that sees the
//! latest content, which compiles.

use shadelab::watcher;
use shadelab_render::Lab;
use shadelab_render::lab::CheckedPrograms;
use shadelab_render::workspace_root;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

fn wait_for(what: &str, done: impl Fn() -> bool) {
    let started = Instant::now();
    while !done() {
        assert!(started.elapsed() < Duration::from_secs(10), "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn every_kind_of_save_ends_in_one_reload_of_the_latest_content() {
    let root = std::env::temp_dir().join(format!("shadelab-watch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("shadow")).unwrap();
    for name in Lab::Shadow.files() {
        std::fs::copy(workspace_root().join("shaders/shadow").join(name), root.join("shadow").join(name)).unwrap();
    }
    let file = root.join("shadow/shadow.wgsl");
    let original = std::fs::read_to_string(&file).unwrap();
    let reloads = Arc::new(AtomicUsize::new(0));
    let counter = Arc::clone(&reloads);
    let _watcher = watcher::watch(&root, move || {
        counter.fetch_add(1, Ordering::SeqCst);
    })
    .unwrap();
    std::thread::sleep(Duration::from_millis(200));

    // What a reload would see now: the file's content, and whether it compiles.
    let compiles = || CheckedPrograms::check(&Lab::Shadow.load(&root).unwrap()).is_ok();
    let mut version = 0;
    let mut next = || {
        version += 1;
        format!("{original}\n// save {version}\n")
    };
    let settle = |expect_at_least: usize, latest: &str| {
        wait_for("a reload", || reloads.load(Ordering::SeqCst) >= expect_at_least);
        std::thread::sleep(watcher::DEBOUNCE * 3);
        assert_eq!(std::fs::read_to_string(&file).unwrap(), latest);
        assert!(compiles());
    };

    // In place.
    let text = next();
    std::fs::write(&file, &text).unwrap();
    settle(1, &text);

    // Temporary file renamed over the original.
    let n = reloads.load(Ordering::SeqCst);
    let text = next();
    let temp = root.join("shadow/.shadow.wgsl.swp");
    std::fs::write(&temp, &text).unwrap();
    std::fs::rename(&temp, &file).unwrap();
    settle(n + 1, &text);

    // Deleted, then written again.
    let n = reloads.load(Ordering::SeqCst);
    std::fs::remove_file(&file).unwrap();
    std::thread::sleep(Duration::from_millis(20));
    let text = next();
    std::fs::write(&file, &text).unwrap();
    settle(n + 1, &text);

    // Twenty saves in quick succession: debounced into few reloads, the last one after the
    // last write.
    let n = reloads.load(Ordering::SeqCst);
    let mut text = String::new();
    for _ in 0..20 {
        text = next();
        std::fs::write(&file, &text).unwrap();
        std::thread::sleep(Duration::from_millis(5));
    }
    settle(n + 1, &text);
    let burst = reloads.load(Ordering::SeqCst) - n;
    assert!(burst <= 3, "20 quick saves gave {burst} reloads");
    println!("reloads: {} in all, {burst} for the burst of 20", reloads.load(Ordering::SeqCst));
    let _ = std::fs::remove_dir_all(&root);
}
