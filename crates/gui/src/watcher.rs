//! Watching the student's shader folder: every save, however the editor makes it (in place,
//! or a temporary file renamed over the original as vim and VS Code do), ends in one reload
//! once the writes settle.

use notify_debouncer_full::notify::RecursiveMode;
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache, new_debouncer};
use std::path::Path;
use std::time::Duration;

/// Quiet time after the last write before a reload: long enough to swallow a half-written
/// file and an editor's rename dance, short enough to feel immediate.
pub const DEBOUNCE: Duration = Duration::from_millis(120);

pub type Watcher = Debouncer<notify_debouncer_full::notify::RecommendedWatcher, RecommendedCache>;

/// Calls `on_change` after WGSL files under `root` were created, changed, renamed or removed.
pub fn watch(root: &Path, on_change: impl Fn() + Send + 'static) -> Result<Watcher, String> {
    let mut debouncer = new_debouncer(DEBOUNCE, None, move |result: DebounceEventResult| match result {
        Ok(events) => {
            let relevant = events
                .iter()
                .any(|e| !e.kind.is_access() && e.paths.iter().any(|p| p.extension().is_some_and(|x| x == "wgsl")));
            if relevant {
                on_change();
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
