//! A headless Chromium driven through the DevTools protocol over a pipe
//! (`--remote-debugging-pipe`: JSON messages ended by a NUL byte on file descriptors 3 and 4),
//! so the test needs no WebSocket client and no Node. What the browser test and the frame
//! bench both use; the test's input and page helpers are in `input.rs`.

use serde_json::{Value, json};
use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Write};
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// The flags that give a headless Chromium a WebGPU device on SwiftShader whose canvas is
/// composited: Dawn on SwiftShader's Vulkan, and the compositor on Vulkan too, so the canvas's
/// images can be shared (with ANGLE's GL alone the device is destroyed at the first present).
const WEBGPU_FLAGS: &[&str] = &[
    "--enable-unsafe-webgpu",
    "--use-webgpu-adapter=swiftshader",
    "--enable-gpu",
    "--enable-features=Vulkan",
    "--use-vulkan=swiftshader",
];

/// What the browser offers the page to draw with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Graphics {
    /// WebGPU on SwiftShader (and WebGL2).
    WebGpu,
    /// WebGL2 alone (ANGLE on SwiftShader): `navigator.gpu` is there, but its adapter request
    /// answers none.
    WebGl2,
    /// Neither.
    None,
}

impl Graphics {
    fn flags(self) -> &'static [&'static str] {
        match self {
            Graphics::WebGpu => WEBGPU_FLAGS,
            Graphics::WebGl2 => &[],
            Graphics::None => &["--disable-3d-apis"],
        }
    }
}

const FLAGS: &[&str] = &[
    "--headless=new",
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
    "--window-size=1400,900",
    "--remote-debugging-pipe",
];

pub struct Browser {
    child: Child,
    to: std::io::PipeWriter,
    from: Receiver<Value>,
    next_id: u64,
    session: String,
    /// Console messages and exceptions seen so far, for a failing test's message.
    pub console: Vec<String>,
    /// The browser's other events, in order, until waited for.
    events: VecDeque<Value>,
}

/// The Chromium to drive: `SHADELAB_CHROMIUM`, or the first of Debian's, Ubuntu's snap and
/// Google's names found on `PATH`.
fn chromium() -> std::path::PathBuf {
    if let Some(program) = std::env::var_os("SHADELAB_CHROMIUM") {
        return program.into();
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|name| std::env::split_paths(&path).map(|dir| dir.join(name)).find(|p| p.is_file()))
        .unwrap_or_else(|| {
            panic!(
                "the browser tests need Chromium: on Debian `apt-get install chromium` (./dev test does), on \
                 Ubuntu `snap install chromium`, or SHADELAB_CHROMIUM set to a Chromium or Chrome program"
            )
        })
}

impl Browser {
    /// Starts Chromium ([`chromium`]) with a fresh profile in `profile` and opens one page.
    pub fn start(profile: &Path, graphics: Graphics) -> Self {
        let (chrome_reads, to) = std::io::pipe().expect("a pipe");
        let (from, chrome_writes) = std::io::pipe().expect("a pipe");
        let (read_fd, write_fd) = (chrome_reads.as_raw_fd(), chrome_writes.as_raw_fd());
        let program = chromium();
        let mut command = Command::new(&program);
        command
            .args(FLAGS)
            .args(graphics.flags())
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        // The write end is moved out of 3's way first, should it be there. A descriptor already
        // at its place is not duplicated (dup2 onto itself leaves it closed on exec, and the
        // pipe's ends are made so) but kept open across exec.
        let place = |fd: i32, at: i32| {
            // SAFETY: dup2 and fcntl are async-signal-safe; `fd` is open in the child.
            let done = unsafe { if fd == at { libc::fcntl(fd, libc::F_SETFD, 0) } else { libc::dup2(fd, at) } };
            if done < 0 { Err(std::io::Error::last_os_error()) } else { Ok(()) }
        };
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            command.pre_exec(move || {
                let write_fd = if write_fd == 3 { libc::dup(write_fd) } else { write_fd };
                if write_fd < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                place(read_fd, 3)?;
                place(write_fd, 4)
            });
        }
        let child = command.spawn().unwrap_or_else(|e| panic!("{} does not start: {e}", program.display()));
        drop((chrome_reads, chrome_writes));
        let (sink, messages) = channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(from);
            let mut message = Vec::new();
            while reader.read_until(0, &mut message).is_ok_and(|n| n > 0) {
                message.pop();
                if let Ok(value) = serde_json::from_slice(&message)
                    && sink.send(value).is_err()
                {
                    break;
                }
                message.clear();
            }
        });
        let mut browser = Self {
            child,
            to,
            from: messages,
            next_id: 0,
            session: String::new(),
            console: Vec::new(),
            events: VecDeque::new(),
        };
        let target = browser.call_browser("Target.createTarget", json!({ "url": "about:blank" }));
        let target = target["targetId"].as_str().expect("a target id").to_owned();
        let attached = browser.call_browser("Target.attachToTarget", json!({ "targetId": target, "flatten": true }));
        browser.session = attached["sessionId"].as_str().expect("a session").to_owned();
        browser.call("Runtime.enable", json!({}));
        browser.call("Page.enable", json!({}));
        browser
    }

    fn send(&mut self, method: &str, params: Value, session: Option<String>) -> Result<Value, Value> {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({ "id": id, "method": method, "params": params });
        if let Some(session) = session {
            message["sessionId"] = session.into();
        }
        let mut bytes = serde_json::to_vec(&message).expect("JSON");
        bytes.push(0);
        self.to.write_all(&bytes).expect("chromium reads its pipe");
        let deadline = Instant::now() + Duration::from_secs(120);
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.from.recv_timeout(left) {
                Ok(m) if m["id"] == id => {
                    return match m.get("error") {
                        Some(error) => Err(error.clone()),
                        None => Ok(m["result"].clone()),
                    };
                }
                Ok(m) => self.note(m),
                Err(RecvTimeoutError::Timeout) => panic!("chromium did not answer {method}"),
                Err(RecvTimeoutError::Disconnected) => panic!("chromium ended while asked {method}"),
            }
        }
    }

    fn note(&mut self, m: Value) {
        match m["method"].as_str() {
            Some("Runtime.consoleAPICalled") => {
                let args = m["params"]["args"].as_array().cloned().unwrap_or_default();
                let text: Vec<String> =
                    args.iter().map(|a| a["value"].as_str().map_or_else(|| a.to_string(), str::to_owned)).collect();
                self.console.push(text.join(" "));
            }
            Some("Runtime.exceptionThrown") => {
                self.console.push(format!("exception: {}", m["params"]["exceptionDetails"]));
            }
            Some(_) => self.events.push_back(m),
            None => {}
        }
    }

    /// A command to the browser itself (not to the page).
    pub fn call_browser(&mut self, method: &str, params: Value) -> Value {
        self.send(method, params, None).unwrap_or_else(|e| panic!("{method} failed: {e}"))
    }

    /// A command to the page.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        self.try_call(method, params).unwrap_or_else(|e| panic!("{method} failed: {e}"))
    }

    /// A command to the page, which may fail (an evaluation in a document being replaced).
    pub fn try_call(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        let session = self.session.clone();
        self.send(method, params, Some(session))
    }

    /// Forgets the events named `method` seen so far, so that a wait for the next one is not
    /// answered by an earlier one.
    pub fn forget_events(&mut self, method: &str) {
        self.events.retain(|e| e["method"] != method);
    }

    /// The parameters of the first event named `method` for which `wanted` holds, waiting up
    /// to `within` for it; earlier events of that name are dropped.
    pub fn wait_event(&mut self, method: &str, within: Duration, wanted: impl Fn(&Value) -> bool) -> Value {
        let deadline = Instant::now() + within;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.next_event(method, left) {
                Some(params) if wanted(&params) => return params,
                Some(_) => {}
                None => panic!("chromium sent no {method} within {within:?}"),
            }
        }
    }

    /// The parameters of the next event named `method`, waiting up to `within` for it (none
    /// for one already sent); `None` when none came.
    pub fn next_event(&mut self, method: &str, within: Duration) -> Option<Value> {
        let deadline = Instant::now() + within;
        loop {
            if let Some(i) = self.events.iter().position(|e| e["method"] == method) {
                let event = self.events.remove(i).expect("an event at its index");
                return Some(event["params"].clone());
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match self.from.recv_timeout(left) {
                Ok(m) => self.note(m),
                Err(RecvTimeoutError::Timeout) => return None,
                Err(RecvTimeoutError::Disconnected) => panic!("chromium ended while {method} was awaited"),
            }
        }
    }

    /// The value of the JavaScript expression `expression`.
    pub fn evaluate(&mut self, expression: &str) -> Value {
        let r = self.call("Runtime.evaluate", json!({ "expression": expression, "returnByValue": true }));
        r["result"]["value"].clone()
    }

    /// Opens `url` and waits for its document's load event.
    pub fn navigate(&mut self, url: &str) {
        self.forget_events("Page.loadEventFired");
        self.call("Page.navigate", json!({ "url": url }));
        self.wait_event("Page.loadEventFired", Duration::from_secs(120), |_| true);
    }

    /// The page as a PNG, decoded.
    pub fn screenshot(&mut self) -> image::RgbaImage {
        let shot = self.call("Page.captureScreenshot", json!({ "format": "png" }));
        let png = base64(shot["data"].as_str().expect("screenshot data"));
        image::load_from_memory(&png).expect("a PNG").to_rgba8()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The bytes of base64 `text` (a screenshot's, a screencast frame's).
pub fn base64(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let digits: Vec<u8> = text.bytes().filter_map(value).collect();
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let n = chunk.iter().enumerate().fold(0u32, |n, (i, &d)| n | u32::from(d) << (18 - 6 * i));
        out.extend_from_slice(&n.to_be_bytes()[1..chunk.len()]);
    }
    out
}
