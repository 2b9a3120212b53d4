//! What the page says it shows: the JSON it publishes in `window.shadelabStatus` after every
//! frame, and waits for a status of which a condition holds. A wait is answered by the page's
//! next frame (it fires `shadelabstatus` on the window when it publishes), not by polling at an
//! interval.

use crate::cdp::Browser;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// Resolves with the status once the page has published one whose frame count is not `SEEN`:
/// at once if the status there is already such a one, else at the page's next publication,
/// or after a second with whatever is there (so that the caller can look at its deadline).
const NEXT_STATUS: &str = "new Promise(resolve => {
  const read = () => window.shadelabStatus ?? null;
  const frames = s => { try { return JSON.parse(s).frames; } catch (e) { return null; } };
  const now = read();
  if (now !== null && frames(now) !== SEEN) { resolve(now); return; }
  const timer = setTimeout(() => resolve(read()), 1000);
  addEventListener('shadelabstatus', () => { clearTimeout(timer); resolve(read()); }, { once: true });
})";

/// The status published after the frame numbered other than `seen`, or whatever is there
/// within a second; null while the page has published none (or its document is being
/// replaced).
fn next_status(browser: &mut Browser, seen: Option<u64>) -> Value {
    let seen = seen.map_or("null".to_owned(), |n| n.to_string());
    let expression = NEXT_STATUS.replace("SEEN", &seen);
    let evaluated = browser
        .try_call("Runtime.evaluate", json!({ "expression": expression, "returnByValue": true, "awaitPromise": true }));
    let text = evaluated.ok().and_then(|r| r["result"]["value"].as_str().map(str::to_owned));
    text.and_then(|s| serde_json::from_str(&s).ok()).unwrap_or(Value::Null)
}

/// The page's status once `ready` holds of it, within `within`; a screenshot of the page is
/// written where the failure says if it never does.
pub fn wait_within(browser: &mut Browser, what: &str, within: Duration, ready: impl Fn(&Value) -> bool) -> Value {
    let deadline = Instant::now() + within;
    let mut seen = None;
    loop {
        let status = next_status(browser, seen);
        if ready(&status) {
            return status;
        }
        seen = status["frames"].as_u64();
        if Instant::now() >= deadline {
            let shot = std::env::temp_dir().join("shadelab-browser-failure.png");
            let _ = browser.screenshot().save(&shot);
            panic!(
                "the page never showed {what} within {within:?}; the page as it was: {}; last status {status}; \
                 console:\n{}",
                shot.display(),
                browser.console.join("\n")
            );
        }
    }
}
