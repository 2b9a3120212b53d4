//! A user's input to the page, as the browser delivers it: the pointer, keys, pastes, reloads,
//! a download and the file picker.

use crate::cdp::Browser;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Waits until the page has run the animation frame after the input delivered so far: the
/// page's frames run in animation frames, and one queued before this wait's own (by the input)
/// has run once the second of its frames has begun. A document being replaced (the input
/// reloaded the page) has no frame to wait for.
pub fn next_frame(browser: &mut Browser) {
    let _ = browser.try_call(
        "Runtime.evaluate",
        json!({
            "expression": "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))",
            "awaitPromise": true,
        }),
    );
}

/// Sends one mouse event; the page's next frame is waited for unless `then_frame` is false.
fn mouse_event(browser: &mut Browser, kind: &str, [x, y]: [f32; 2], buttons: u32, then_frame: bool) {
    let mut event = json!({ "type": kind, "x": x, "y": y, "buttons": buttons });
    if kind != "mouseMoved" {
        event["button"] = "left".into();
        event["clickCount"] = 1.into();
    } else if buttons != 0 {
        event["button"] = "left".into();
    }
    browser.call("Input.dispatchMouseEvent", event);
    if then_frame {
        next_frame(browser);
    }
}

fn mouse(browser: &mut Browser, kind: &str, at: [f32; 2], buttons: u32) {
    mouse_event(browser, kind, at, buttons, true);
}

/// Moves the pointer to `at` with no button down.
pub fn hover(browser: &mut Browser, at: [f32; 2]) {
    mouse(browser, "mouseMoved", at, 0);
}

/// Moves the pointer to (x, y) and clicks there; egui takes a press as a click only where the
/// pointer already is, so it moves first and the page gets a frame. The button goes down and
/// up at once: a press held longer than egui's click time (0.8 s, two slow frames of a page
/// on a busy CPU) is not a click.
pub fn click(browser: &mut Browser, x: f32, y: f32) {
    mouse(browser, "mouseMoved", [x, y], 0);
    mouse_event(browser, "mousePressed", [x, y], 1, false);
    mouse(browser, "mouseReleased", [x, y], 0);
}

/// Presses the left button at `from`, moves to `to` in steps of at most `step` pixels (a frame
/// of the page's each), and lets go there.
pub fn drag(browser: &mut Browser, from: [f32; 2], to: [f32; 2], step: f32) {
    mouse(browser, "mouseMoved", from, 0);
    mouse(browser, "mousePressed", from, 1);
    let steps = ((to[0] - from[0]).abs().max((to[1] - from[1]).abs()) / step).ceil().max(1.0) as u32;
    for i in 1..=steps {
        let t = i as f32 / steps as f32;
        mouse(browser, "mouseMoved", [0, 1].map(|c| from[c] + (to[c] - from[c]) * t), 1);
    }
    mouse(browser, "mouseReleased", to, 0);
}

/// Presses `key` (a DOM key name such as "a"; `code` "KeyA", Windows key code 65) with
/// `modifiers` (2: Ctrl).
pub fn press(browser: &mut Browser, key: &str, code: &str, key_code: u32, modifiers: u32) {
    for kind in ["rawKeyDown", "keyUp"] {
        browser.call(
            "Input.dispatchKeyEvent",
            json!({ "type": kind, "key": key, "code": code, "windowsVirtualKeyCode": key_code, "modifiers": modifiers }),
        );
    }
}

/// Holds a key down for `frames` of the page's frames, then lets it go: egui reads a held key
/// in each frame between the two.
pub fn hold(browser: &mut Browser, key: &str, code: &str, key_code: u32, frames: usize) {
    let event = |kind: &str| json!({ "type": kind, "key": key, "code": code, "windowsVirtualKeyCode": key_code });
    browser.call("Input.dispatchKeyEvent", event("rawKeyDown"));
    for _ in 0..frames {
        next_frame(browser);
    }
    browser.call("Input.dispatchKeyEvent", event("keyUp"));
}

/// Pastes `text` where the page's focus is, as the browser delivers a paste (a typed text goes
/// through egui's one-line text agent, which drops line breaks).
pub fn paste(browser: &mut Browser, text: &str) {
    let text = serde_json::to_string(text).expect("JSON");
    browser.evaluate(&format!(
        "(() => {{ const data = new DataTransfer(); data.setData('text/plain', {text}); \
         document.dispatchEvent(new ClipboardEvent('paste', {{ clipboardData: data, bubbles: true }})); }})()"
    ));
}

/// Makes the browser save downloads into `folder`, each under its id, and report them.
pub fn save_downloads(browser: &mut Browser, folder: &Path) {
    std::fs::create_dir_all(folder).expect("a downloads folder");
    browser.call_browser(
        "Browser.setDownloadBehavior",
        json!({ "behavior": "allowAndName", "downloadPath": folder, "eventsEnabled": true }),
    );
}

/// After `start` (a click, say) the download it begins, once the browser has saved it in
/// `folder` (see [`save_downloads`]): its suggested name and its path.
pub fn download(browser: &mut Browser, folder: &Path, start: impl FnOnce(&mut Browser)) -> (String, PathBuf) {
    browser.forget_events("Browser.downloadWillBegin");
    browser.forget_events("Browser.downloadProgress");
    start(browser);
    let begun = browser.wait_event("Browser.downloadWillBegin", Duration::from_secs(30), |_| true);
    let guid = begun["guid"].as_str().expect("a download id").to_owned();
    let done = browser.wait_event("Browser.downloadProgress", Duration::from_secs(30), |p| {
        p["guid"] == guid.as_str() && p["state"] != "inProgress"
    });
    assert_eq!(done["state"], "completed", "the download did not complete: {done}");
    (begun["suggestedFilename"].as_str().unwrap_or_default().to_owned(), folder.join(guid))
}

/// After `open` (a click on the page's upload button, say) opens the browser's file picker,
/// picks `file` in it, as a user choosing it would.
pub fn pick_file(browser: &mut Browser, file: &Path, open: impl FnOnce(&mut Browser)) {
    browser.call("Page.setInterceptFileChooserDialog", json!({ "enabled": true }));
    browser.forget_events("Page.fileChooserOpened");
    open(browser);
    let chooser: Value = browser.wait_event("Page.fileChooserOpened", Duration::from_secs(30), |_| true);
    browser
        .call("DOM.setFileInputFiles", json!({ "files": [file], "backendNodeId": chooser["backendNodeId"].clone() }));
    browser.call("Page.setInterceptFileChooserDialog", json!({ "enabled": false }));
}
