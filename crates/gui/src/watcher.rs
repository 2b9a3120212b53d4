//! Watching the student's shader folder: every save, however the editor makes it (in place,
//! or a temporary file renamed over the original as vim and VS Code do), ends in one reload
//! once the writes settle: no event for [`DEBOUNCE`], then the same content read twice
//! [`SETTLE`] apart.
//!
//! The rule is [`Settle`], which is given the time of each event and of each look rather
//! than reading a clock, so its test decides what "5 ms apart" means whatever the machine's
//! speed; [`watch`] feeds it the file system's events and the real clock.

use notify_debouncer_full::notify::{self, RecommendedWatcher, RecursiveMode, Watcher as _};
use std::path::Path;
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// Quiet time after the last event before the content is read: an editor's save (truncate
/// and write, or write a temporary file and rename it) raises its events within a few
/// milliseconds, and every millisecond here is one the student waits for the picture.
pub const DEBOUNCE: Duration = Duration::from_millis(20);

/// How long the content must stay the same after the quiet time: a file written in pieces
/// with pauses (an editor flushing a large buffer, a slow disk) is still changing, and is not
/// reloaded half-written; its next write raises the next event.
pub const SETTLE: Duration = Duration::from_millis(8);

/// The file system watcher; the folder is watched until it is dropped.
pub struct Watcher {
    _watcher: RecommendedWatcher,
}

/// When to reload: after a quiet [`DEBOUNCE`] since the last event, the folder's content is
/// read, and read again [`SETTLE`] later; it is reloaded when both reads agree and differ from
/// what the last reload saw (an editor that deletes and re-creates a file, or saves it
/// unchanged, costs no reload). An event meanwhile starts the quiet time again.
#[derive(Clone, Debug)]
pub struct Settle {
    state: Phase,
    /// The content the last reload saw (at first, the content when watching began).
    seen: u64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// No event since the last decision.
    Quiet,
    /// Waiting for [`DEBOUNCE`] without events.
    Pending { last_event: Instant },
    /// The content read at `since`, to be read again [`SETTLE`] later.
    Settling { key: u64, since: Instant },
}

impl Settle {
    /// Starts from `seen`, the folder's content now ([`content_key`]).
    pub fn new(seen: u64) -> Self {
        Self { state: Phase::Quiet, seen }
    }

    /// A relevant event (a WGSL file created, changed, renamed or removed) at `now`.
    pub fn event(&mut self, now: Instant) {
        self.state = Phase::Pending { last_event: now };
    }

    /// When [`Self::poll`] has something to decide; `None` until the next event.
    pub fn deadline(&self) -> Option<Instant> {
        match self.state {
            Phase::Quiet => None,
            Phase::Pending { last_event } => Some(last_event + DEBOUNCE),
            Phase::Settling { since, .. } => Some(since + SETTLE),
        }
    }

    /// Looks at `now`, reading the folder's content with `key` when the rule needs it: true
    /// when the folder is to be reloaded now.
    pub fn poll(&mut self, now: Instant, key: impl FnOnce() -> u64) -> bool {
        match self.state {
            Phase::Pending { last_event } if now >= last_event + DEBOUNCE => {
                self.state = Phase::Settling { key: key(), since: now };
                false
            }
            Phase::Settling { key: first, since } if now >= since + SETTLE => {
                let again = key();
                if again != first {
                    // Still changing: it must stay the same for SETTLE from this read.
                    self.state = Phase::Settling { key: again, since: now };
                    return false;
                }
                self.state = Phase::Quiet;
                let changed = again != self.seen;
                self.seen = again;
                changed
            }
            Phase::Quiet | Phase::Pending { .. } | Phase::Settling { .. } => false,
        }
    }
}

/// Calls `on_change` after WGSL files under `root` were created, changed, renamed or removed,
/// when [`Settle`] says so.
pub fn watch(root: &Path, on_change: impl Fn() + Send + 'static) -> Result<Watcher, String> {
    let cannot = |e: notify::Error| format!("cannot watch {}: {e}", root.display());
    let (events, inbox) = channel();
    let mut watcher = notify::recommended_watcher(move |event| {
        let _ = events.send(event);
    })
    .map_err(cannot)?;
    watcher.watch(root, RecursiveMode::Recursive).map_err(cannot)?;
    let folder = root.to_owned();
    let mut settle = Settle::new(content_key(&folder));
    std::thread::Builder::new()
        .name("shadelab watcher".into())
        .spawn(move || {
            loop {
                let next = match settle.deadline() {
                    Some(deadline) => inbox.recv_timeout(deadline.saturating_duration_since(Instant::now())),
                    None => inbox.recv().map_err(|_| RecvTimeoutError::Disconnected),
                };
                match next {
                    Ok(Ok(event)) if relevant(&event) => settle.event(Instant::now()),
                    Ok(Ok(_)) | Err(RecvTimeoutError::Timeout) => {}
                    Ok(Err(e)) => log::warn!("file watcher: {e}"),
                    // The watcher was dropped.
                    Err(RecvTimeoutError::Disconnected) => return,
                }
                if settle.poll(Instant::now(), || content_key(&folder)) {
                    on_change();
                }
            }
        })
        .map_err(|e| format!("cannot watch {}: {e}", root.display()))?;
    Ok(Watcher { _watcher: watcher })
}

/// Whether `event` may have changed a WGSL file (reads do not).
fn relevant(event: &notify::Event) -> bool {
    !event.kind.is_access() && event.paths.iter().any(|p| p.extension().is_some_and(|x| x == "wgsl"))
}

/// A hash of every WGSL file under `root`: its path and bytes (a missing or unreadable file
/// counts as absent).
pub fn content_key(root: &Path) -> u64 {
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
