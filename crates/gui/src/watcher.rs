//! Watching the student's shader folder: every save, however the editor makes it (in place,
//! or a temporary file renamed over the original as vim and VS Code do), ends in one reload
//! once the writes settle: no event for [`DEBOUNCE`], then the same content read twice
//! [`SETTLE`] apart.

use notify_debouncer_full::notify::RecursiveMode;
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache, new_debouncer};
use std::path::Path;
use std::time::Duration;

/// Quiet time after the last event before the content is read: an editor's save (truncate
/// and write, or write a temporary file and rename it) raises its events within a few
/// milliseconds, and every millisecond here is one the student waits for the picture.
pub const DEBOUNCE: Duration = Duration::from_millis(20);

/// How long the content must stay the same after the quiet time: a file written in pieces
/// with pauses (an editor flushing a large buffer, a slow disk) is still changing, and is not
/// reloaded half-written; its next write raises the next event.
pub const SETTLE: Duration = Duration::from_millis(8);

/// How often the debouncer looks for a quiet time.
const TICK: Duration = Duration::from_millis(4);

pub type Watcher = Debouncer<notify_debouncer_full::notify::RecommendedWatcher, RecommendedCache>;

/// Calls `on_change` after WGSL files under `root` were created, changed, renamed or removed,
/// once their content has settled and differs from what the last call saw: an editor that
/// deletes and re-creates a file, or saves it unchanged, costs no reload.
pub fn watch(root: &Path, on_change: impl Fn() + Send + 'static) -> Result<Watcher, String> {
    let folder = root.to_owned();
    let mut seen = content_key(&folder);
    let mut debouncer = new_debouncer(DEBOUNCE, Some(TICK), move |result: DebounceEventResult| match result {
        Ok(events) => {
            let relevant = events
                .iter()
                .any(|e| !e.kind.is_access() && e.paths.iter().any(|p| p.extension().is_some_and(|x| x == "wgsl")));
            if relevant {
                let now = content_key(&folder);
                std::thread::sleep(SETTLE);
                if now != seen && now == content_key(&folder) {
                    seen = now;
                    on_change();
                }
            }
        }
        Err(errors) => {
            for e in errors {
                log::warn!("file watcher: {e}");
            }
        }
    })
    .map_err(|e| format!("cannot watch {}: {e}", root.display()))?;
    debouncer.watch(root, RecursiveMode::Recursive).map_err(|e| format!("cannot watch {}: {e}", root.display()))?;
    Ok(debouncer)
}

/// A hash of every WGSL file under `root`: its path and bytes (a missing or unreadable file
/// counts as absent).
fn content_key(root: &Path) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut files = Vec::new();
    let mut stack = vec![root.to_owned()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if entry.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "wgsl") {
                files.push(path);
            }
        }
    }
    files.sort();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for file in files {
        (file.to_string_lossy(), std::fs::read(&file).ok()).hash(&mut h);
    }
    h.finish()
}
