//! What a student waits for in the web build, in headless Chromium on SwiftShader: the time to
//! the first picture after opening the page (the wasm fetched and started, the bundle
//! fetched, the lab compiled, the first frame on the canvas), and edit-to-pixels (an edit
//! that makes valid code, here a paste into the editor, until the new pictures are on the
//! canvas), each as p50 and p95 with its breakdown. Three kinds of edit: one after a pause,
//! which the editor compiles at once; the last key of a run (valid code pasted shortly after
//! half-typed code, which draws nothing), which it compiles at once too; and a valid key
//! shortly after another (valid code pasted while the pictures of the paste before are being
//! drawn), which it compiles once those are shown or the text has rested. Beside each edit, in
//! the same run, its floor: a redraw that compiles nothing (the depth-map key pressed twice,
//! the second back to the student's scene), which pays the draw, the GPU and the browser's
//! showing of it but no compile and no new pipeline (it draws both pictures, where an edit
//! draws only the student's). Then a redraw at a key that comes while the page is still busy
//! with the last one (0 to 300 ms after its picture was shown), as a student's next key does.
//! Last, the browser's own floor: a bare page that clears a WebGPU canvas at a key.
//! Builds the site first, as the browser test does.
//!
//! The page's only word that the canvas shows a frame is the GPU's `onSubmittedWorkDone`, which
//! headless Chromium gives late; so the bench also watches what the compositor shows (the
//! DevTools screencast, each frame with the time it was swapped in) and times each edit and
//! each redraw until the student's picture there changes: the pixels themselves. The edits
//! alternate the open file between the handout's text and the reference's, so that each one
//! changes the picture.
//!
//! Every time is the page's own clock (`performance.now()`, from the navigation's start): the
//! page stamps each status it publishes, and a listener in the page keeps the first status
//! that shows each step, so how often the bench looks does not change what it measures. Each
//! load starts from a blank page (the last one's teardown is not counted); an edit is made
//! once the page is idle (the live verdicts of the last one are in).
//!
//! With `SHADELAB_TRACE` naming a file, Chromium's trace of the last round (an edit after a
//! pause, its redraw, the last key of a run; each paste marked `shadelab-paste`; every
//! process: the page's threads, the GPU process's, the compositor's) is written there, for
//! Perfetto or `chrome://tracing`: where a redraw's time goes.
//!
//! `cargo bench -p shadelab-web --bench page_latency`

// The browser test's driver, input, the page's status and the server.
#[path = "../tests/browser/cdp.rs"]
#[expect(dead_code, reason = "the bench drives the page on WebGPU only")]
mod cdp;
#[path = "../tests/browser/input.rs"]
#[expect(dead_code, reason = "the bench clicks, selects, pastes and presses keys only")]
mod input;
#[path = "../tests/browser/page.rs"]
mod page;
#[path = "../tests/browser/serve.rs"]
mod serve;

mod hosted;

use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// Page loads timed: the first fetches everything; later ones find the wasm and the bundle
/// in the browser's cache, as a student's next visit does.
const LOADS: usize = 7;
const EDITS: usize = 15;

/// Kept in every document the browser opens: per step, the page's clock at the first status
/// that shows it; and for an edit being watched (`shadelabWatch`), the first status of the
/// frame that compiled it and the first showing its pictures.
const RECORDER: &str = "window.shadelabFirst = {};
addEventListener('shadelabstatus', () => {
  let s;
  try { s = JSON.parse(window.shadelabStatus); } catch (e) { return; }
  const first = window.shadelabFirst;
  if (first.ready === undefined && s.state === 'ready') first.ready = s.now_ms;
  if (first.shown === undefined && s.shown >= 1) { first.shown = s.now_ms; first.compile_ms = s.compile_ms; }
  const watch = window.shadelabWatch;
  if (watch && watch.compiles !== undefined && watch.compiled === undefined && s.compiles > watch.compiles)
    watch.compiled = s.now_ms;
  const drawn = watch && (watch.compiles !== undefined
    ? s.compiles > watch.compiles && s.drawn_compile === s.compiles
    : s.draws > watch.draws);
  if (drawn && watch.hit === undefined && s.shown >= s.draws) {
    watch.hit = s.now_ms; watch.compile_ms = s.compile_ms; watch.draw_ms = s.draw_ms;
  }
});";

/// The browser's own floor: a page that only clears a WebGPU canvas of the student's picture's
/// size to another grey at each key, timed as the page's steps are.
const FLOOR_PAGE: &str = r#"<!doctype html>
<canvas id="c" width="480" height="360"></canvas>
<script type="module">
const device = await (await navigator.gpu.requestAdapter()).requestDevice();
const context = document.getElementById("c").getContext("webgpu");
context.configure({ device, format: navigator.gpu.getPreferredCanvasFormat() });
let grey = 0.1;
function draw() {
  const encoder = device.createCommandEncoder();
  const view = context.getCurrentTexture().createView();
  const clearValue = [grey, grey, grey, 1];
  encoder.beginRenderPass({ colorAttachments: [{ view, clearValue, loadOp: "clear", storeOp: "store" }] }).end();
  device.queue.submit([encoder.finish()]);
}
addEventListener("keydown", () => { grey = 1.0 - grey; requestAnimationFrame(draw); });
requestAnimationFrame(draw);
window.floorReady = true;
</script>"#;

/// What the compositor shows, frame by frame (`Page.startScreencast`).
struct Screen {
    /// The last frame sent.
    shown: Option<image::RgbaImage>,
    /// Frame pixels per CSS pixel.
    scale: f32,
}

/// The screencast's frame width: small, since the browser encodes each frame on the cores the
/// page draws with.
const SCREEN_WIDTH: u32 = 700;

impl Screen {
    fn start(browser: &mut cdp::Browser) -> Self {
        let params = json!({ "format": "png", "maxWidth": SCREEN_WIDTH, "maxHeight": 2000, "everyNthFrame": 1 });
        browser.call("Page.startScreencast", params);
        Self { shown: None, scale: 1.0 }
    }

    /// The next frame within `within`: when it was swapped in (ms since the epoch), and its
    /// picture. Acknowledged at once: the browser sends no other until it is.
    fn next(&mut self, browser: &mut cdp::Browser, within: Duration) -> Option<(f64, image::RgbaImage)> {
        let frame = browser.next_event("Page.screencastFrame", within)?;
        browser.call("Page.screencastFrameAck", json!({ "sessionId": frame["sessionId"] }));
        let png = cdp::base64(frame["data"].as_str().expect("frame data"));
        let picture = image::load_from_memory(&png).expect("a PNG").to_rgba8();
        if let Some(width) = frame["metadata"]["deviceWidth"].as_f64() {
            self.scale = picture.width() as f32 / width as f32;
        }
        Some((frame["metadata"]["timestamp"].as_f64().expect("a timestamp") * 1e3, picture))
    }

    /// Takes the frames sent so far: the last is what is shown now.
    fn catch_up(&mut self, browser: &mut cdp::Browser) {
        while let Some((_, picture)) = self.next(browser, Duration::ZERO) {
            self.shown = Some(picture);
        }
        if self.shown.is_none() {
            self.shown = self.next(browser, Duration::from_secs(5)).map(|(_, p)| p);
        }
    }

    /// When the region `at` (CSS pixels) first shows something else than it shows now, by the
    /// frames sent within `within`; `None` if it did not.
    fn changed(&mut self, browser: &mut cdp::Browser, at: [f64; 4], within: Duration) -> Option<f64> {
        let before = self.shown.clone()?;
        let deadline = Instant::now() + within;
        loop {
            let (when, picture) = self.next(browser, deadline.saturating_duration_since(Instant::now()))?;
            let moved = differs(&before, &picture, at.map(|v| v as f32 * self.scale));
            self.shown = Some(picture);
            if moved {
                return Some(when);
            }
        }
    }
}

/// Whether at least 10 pixels of the region `at` differ by more than 16 levels in a channel
/// between `a` and `b` (lossless frames, scaled alike: a still picture gives equal pixels, a
/// camera moved for two frames moves its edges).
fn differs(a: &image::RgbaImage, b: &image::RgbaImage, at: [f32; 4]) -> bool {
    let [x, y, w, h] = at.map(|v| v.round().max(0.0) as u32);
    let (mut changed, mut all) = (0usize, 0usize);
    for py in y..(y + h).min(a.height()).min(b.height()) {
        for px in x..(x + w).min(a.width()).min(b.width()) {
            let (p, q) = (a.get_pixel(px, py).0, b.get_pixel(px, py).0);
            all += 1;
            changed += usize::from((0..3).any(|c| p[c].abs_diff(q[c]) > 16));
        }
    }
    all > 0 && changed >= 10
}

/// Evaluates `expression` every 20 ms until it gives something other than null.
fn poll(browser: &mut cdp::Browser, what: &str, expression: &str, within: Duration) -> Value {
    let deadline = Instant::now() + within;
    loop {
        let value = browser.evaluate(expression);
        if !value.is_null() {
            return value;
        }
        assert!(
            Instant::now() < deadline,
            "{what} did not happen within {within:?}; console:\n{}",
            browser.console.join("\n")
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Chromium's tracing of every process, from `start` to `finish`.
struct Trace {
    path: std::path::PathBuf,
}

impl Trace {
    /// The categories a frame's time shows in: tasks per thread, the GPU process's and the
    /// compositor's steps, WebGPU's commands, V8's samples of the page's own functions (the
    /// wasm's names: which of the page's steps a long frame spent its time in), and the
    /// bench's marks at each paste.
    const CATEGORIES: &str = "toplevel,gpu,viz,cc,benchmark,blink,blink.user_timing,v8.execute,disabled-by-default-devtools.timeline,\
        disabled-by-default-gpu.service,disabled-by-default-viz.gpu_composite_time,disabled-by-default-gpu.dawn,disabled-by-default-v8.cpu_profiler";

    fn start(browser: &mut cdp::Browser, path: std::path::PathBuf) -> Self {
        let params =
            json!({ "traceConfig": { "includedCategories": Self::CATEGORIES.split(',').collect::<Vec<_>>() } });
        browser.call_browser("Tracing.start", params);
        Self { path }
    }

    fn finish(self, browser: &mut cdp::Browser) {
        browser.call_browser("Tracing.end", json!({}));
        let mut events = Vec::new();
        loop {
            if browser.next_event("Tracing.tracingComplete", Duration::ZERO).is_some() {
                while let Some(data) = browser.next_event("Tracing.dataCollected", Duration::ZERO) {
                    events.extend(data["value"].as_array().cloned().unwrap_or_default());
                }
                break;
            }
            if let Some(data) = browser.next_event("Tracing.dataCollected", Duration::from_millis(200)) {
                events.extend(data["value"].as_array().cloned().unwrap_or_default());
            }
        }
        let text = serde_json::to_string(&json!({ "traceEvents": events })).expect("JSON");
        std::fs::write(&self.path, text).unwrap_or_else(|e| panic!("{}: {e}", self.path.display()));
        println!("The trace of the last round ({} events): {}\n", events.len(), self.path.display());
    }
}

/// The `q` quantile (0 to 1) of `values`, the nearest rank.
fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len()) - 1]
}

fn row(what: &str, values: &[f64]) {
    if values.is_empty() {
        println!("| {what} | - | - |");
        return;
    }
    println!("| {what} | {:.0} ms | {:.0} ms |", quantile(values, 0.5), quantile(values, 0.95));
}

/// One edit timed from its paste, on the page's clock: until the compositor showed the
/// student's new picture (NaN when not seen within 30 s), until the GPU's word of its
/// pictures, until the status of the frame that compiled it; that frame's compile and draw.
struct Edit {
    t0: f64,
    shown: f64,
    word: f64,
    compiled: f64,
    compile: f64,
    draw: f64,
}

impl Edit {
    /// From the paste until the frame that compiled it began its compile: the rest waited for,
    /// the frames before and that frame's UI.
    fn wait(&self) -> f64 {
        self.compiled - self.compile - self.draw
    }
}

/// Selects the whole text of the focused editor, as Ctrl+A does.
fn select_all(browser: &mut cdp::Browser) {
    input::press(browser, "a", "KeyA", 65, 2);
}

/// Waits for the watched step's first status (`shadelabWatch.hit`).
fn watched(browser: &mut cdp::Browser, what: &str) -> Value {
    poll(
        browser,
        what,
        "window.shadelabWatch && window.shadelabWatch.hit !== undefined ? window.shadelabWatch : null",
        Duration::from_secs(120),
    )
}

/// Pastes `text` over the selection, watched from the paste until the student's picture at
/// `yours` changes on screen and its pictures are on the canvas.
fn timed_paste(browser: &mut cdp::Browser, screen: &mut Screen, origin: f64, yours: [f64; 4], text: &str) -> Edit {
    let text = serde_json::to_string(text).expect("JSON");
    screen.catch_up(browser);
    browser.evaluate(&format!(
        "(() => {{ performance.mark('shadelab-paste');
           window.shadelabWatch = {{ compiles: JSON.parse(window.shadelabStatus).compiles, t0: performance.now() }};
           const data = new DataTransfer(); data.setData('text/plain', {text});
           document.dispatchEvent(new ClipboardEvent('paste', {{ clipboardData: data, bubbles: true }})); }})()"
    ));
    let shown = screen.changed(browser, yours, Duration::from_secs(30));
    let watch = watched(browser, "the edit's pictures");
    let at = |key: &str| watch[key].as_f64().unwrap_or_else(|| panic!("the watch's {key}: {watch}"));
    let t0 = at("t0");
    Edit {
        t0,
        shown: shown.map_or(f64::NAN, |t| t - origin - t0),
        word: at("hit") - t0,
        compiled: at("compiled") - t0,
        compile: at("compile_ms"),
        draw: at("draw_ms"),
    }
}

/// Once the page is idle, pastes `first` over the editor's text at `editor` and, as soon as
/// the frame that compiled it has been published, `second`, timed as [`timed_paste`] times an
/// edit: the second edit, and how long after the first it came (before the text settled, or
/// it would be a pause's edit).
fn two_pastes(
    browser: &mut cdp::Browser,
    screen: &mut Screen,
    origin: f64,
    yours: [f64; 4],
    [first, second]: [&str; 2],
    editor: (f64, f64),
    idle: impl Fn(&Value) -> bool,
) -> (Edit, f64) {
    let before = page::wait_within(browser, "the page idle", Duration::from_secs(300), idle)["compiles"].clone();
    input::click(browser, editor.0 as f32 + 60.0, editor.1 as f32 + 10.0);
    select_all(browser);
    let t0 = browser
        .evaluate("performance.mark('shadelab-paste-first'), performance.now()")
        .as_f64()
        .expect("the page's clock");
    input::paste(browser, first);
    page::wait_within(browser, "the first paste compiled", Duration::from_secs(30), |s| {
        s["compiles"].as_u64() > before.as_u64()
    });
    select_all(browser);
    let edit = timed_paste(browser, screen, origin, yours, second);
    let gap = edit.t0 - t0;
    assert!(
        gap < shadelab_web::SETTLE.as_secs_f64() * 1e3,
        "the second paste came {gap:.0} ms after the first, after the text settled"
    );
    (edit, gap)
}

fn main() {
    let root = shadelab_render::workspace_root();
    let mut hosted = hosted::Hosted::open("latency-bench");
    let base = hosted.base.clone();
    let browser = &mut hosted.browser;
    browser.call("Page.addScriptToEvaluateOnNewDocument", json!({ "source": RECORDER }));

    // The first picture, load by load.
    let resource_end = |browser: &mut cdp::Browser, test: &str| -> f64 {
        let expression = format!(
            "Math.max(0, ...performance.getEntriesByType('resource').filter(e => {test}).map(e => e.responseEnd))"
        );
        browser.evaluate(&expression).as_f64().unwrap_or(f64::NAN)
    };
    let mut loads = Vec::new();
    for _ in 0..LOADS {
        browser.navigate("about:blank");
        std::thread::sleep(Duration::from_millis(500));
        browser.navigate(&base);
        let first = poll(
            browser,
            "the first picture",
            "window.shadelabFirst && window.shadelabFirst.shown !== undefined ? window.shadelabFirst : null",
            Duration::from_secs(300),
        );
        let wasm = resource_end(browser, "e.name.endsWith('.wasm')");
        let bundle = resource_end(browser, "e.name.includes('/bundle/')");
        let (ready, shown) = (first["ready"].as_f64().unwrap(), first["shown"].as_f64().unwrap());
        loads.push([wasm, bundle, ready, shown, first["compile_ms"].as_f64().unwrap_or(f64::NAN)]);
    }
    let column = |rows: &[[f64; 5]], i: usize| rows.iter().map(|r| r[i]).collect::<Vec<_>>();
    let cold = loads[0];
    println!("The first picture after opening the page ({LOADS} loads; the first fetches everything, the later ones");
    println!("find the wasm and the bundle in the browser's cache): the page's clock from the navigation's start.\n");
    println!("| step, from the navigation's start | p50 | p95 |");
    println!("| --- | ---: | ---: |");
    row("the wasm fetched", &column(&loads, 0));
    row("the bundle fetched", &column(&loads, 1));
    row("the page ready (the lab's renderers made, the student's files compiled)", &column(&loads, 2));
    row("**the first picture on the canvas**", &column(&loads, 3));
    row("of which the first compile", &column(&loads, 4));
    println!(
        "\nThe first load alone: the wasm at {:.0} ms, the bundle at {:.0} ms, ready at {:.0} ms, the first picture at {:.0} ms.\n",
        cold[0], cold[1], cold[2], cold[3]
    );

    // Edit-to-pixels: the open file's text replaced by a paste (alternately the reference's and
    // the handout's: valid code each time, and a new picture), once the page is idle.
    let idle =
        |s: &Value| s["state"] == "ready" && s["checking"] == false && s["shown"].as_u64() >= s["draws"].as_u64();
    let status = page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
    let editor = status["editor"]
        .as_array()
        .expect("the editor's place")
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect::<Vec<_>>();
    let yours: [f64; 4] = status["pictures"]
        .as_array()
        .and_then(|p| p.iter().find(|p| p[0] == "yours"))
        .and_then(|p| p[1].as_array())
        .map(|r| [0, 1, 2, 3].map(|i| r[i].as_f64().unwrap()))
        .expect("the student's picture's place");
    let origin = browser.evaluate("performance.timeOrigin").as_f64().expect("the page's time origin");
    let mut screen = Screen::start(browser);
    // Per edit: until the compositor showed the new picture.
    let mut edit_pixels = Vec::new();
    let mut edits = Vec::new();
    let mut redraws = Vec::new();
    let mut redraw_pixels = Vec::new();
    let mut busy_pixels = Vec::new();
    let [handout, reference] = ["shaders", "solutions"].map(|folder| {
        let name = status["open_file"][0].as_str().expect("an open file").to_owned();
        let lab = status["lab"].as_str().expect("a lab").to_owned();
        std::fs::read_to_string(root.join(folder).join(lab).join(name)).expect("the lab's file")
    });
    // Half-typed code: what a run of keys mostly gives before its last key.
    let broken = format!("{handout}\n@");
    let mut runs = Vec::new();
    let mut run_gaps = Vec::new();
    let mut behinds = Vec::new();
    let mut behind_gaps = Vec::new();
    let mut trace = None;
    for i in 1..=EDITS {
        // An edit after a pause: the reference's text over the handout's.
        page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
        if i == EDITS {
            trace = std::env::var_os("SHADELAB_TRACE").map(|path| Trace::start(browser, path.into()));
        }
        input::click(browser, editor[0] as f32 + 60.0, editor[1] as f32 + 10.0);
        select_all(browser);
        let edit = timed_paste(browser, &mut screen, origin, yours, &reference);
        edit_pixels.push(edit.shown);
        edits.push(edit);
        // The floor: out of the editor, the depth-map key twice, the light's depth map shown and
        // then the scene again: the second redraws the student's scene with the pipelines it
        // has, nothing compiled, timed as the edit is.
        page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
        input::press(browser, "Escape", "Escape", 27, 0);
        let draws = |s: &Value| s["draws"].as_u64().unwrap_or(0);
        let before = draws(&page::wait_within(browser, "the page idle", Duration::from_secs(300), idle));
        screen.catch_up(browser);
        input::press(browser, "t", "KeyT", 84, 0);
        // The depth map shown (the compositor's frames lag the page's word), so that the next
        // change seen is the scene's.
        screen.changed(browser, yours, Duration::from_secs(30)).expect("the depth map shown within 30 s");
        page::wait_within(browser, "the depth map on the canvas", Duration::from_secs(300), |s| {
            idle(s) && draws(s) > before
        });
        screen.catch_up(browser);
        browser.evaluate(
            "window.shadelabWatch = { draws: JSON.parse(window.shadelabStatus).draws, t0: performance.now() }",
        );
        input::press(browser, "t", "KeyT", 84, 0);
        let shown = screen.changed(browser, yours, Duration::from_secs(30));
        let t0 = browser.evaluate("window.shadelabWatch.t0").as_f64().unwrap();
        redraw_pixels.push(shown.map_or(f64::NAN, |t| t - origin - t0));
        // A key while the page is still busy with that redraw: a student's next key comes
        // whenever it comes, not once the page is idle. The depth-map key again, 0 to 300 ms
        // after the scene was shown, timed until the depth map is shown.
        std::thread::sleep(Duration::from_millis(100 * (i as u64 % 4)));
        let t1 = browser.evaluate("performance.now()").as_f64().unwrap();
        input::press(browser, "t", "KeyT", 84, 0);
        let shown = screen.changed(browser, yours, Duration::from_secs(30));
        busy_pixels.push(shown.map_or(f64::NAN, |t| t - origin - t1));
        // The GPU's word of the redraw, if it came before that key (else it is the later draw's).
        let watch = watched(browser, "the scene's pictures again");
        redraws.extend(watch["hit"].as_f64().filter(|&hit| hit < t1).map(|hit| hit - t0));
        // Back to the scene for the next edit.
        page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
        screen.catch_up(browser);
        input::press(browser, "t", "KeyT", 84, 0);
        screen.changed(browser, yours, Duration::from_secs(30)).expect("the scene shown within 30 s");

        // The last key of a run: half-typed code pasted after a pause (compiled at once, its
        // failure held, nothing drawn), then, before the text settles, the handout's valid
        // text, which is compiled at once: the pictures on screen are of the code before.
        let (run, gap) =
            two_pastes(browser, &mut screen, origin, yours, [&broken, &handout], (editor[0], editor[1]), idle);
        run_gaps.push(gap);
        runs.push(run);

        // A key behind a drawn one: the reference's text pasted after a pause (compiled and
        // drawn at once), then, while its pictures are being drawn, the handout's, which is
        // compiled once they are shown or the text has rested. Timed by the GPU's word only:
        // the screen shows the first paste's picture on the way.
        let (next, gap) =
            two_pastes(browser, &mut screen, origin, yours, [&reference, &handout], (editor[0], editor[1]), idle);
        behind_gaps.push(gap);
        behinds.push(next);
    }
    if let Some(trace) = trace {
        trace.finish(browser);
    }
    // The frames an idle page draws by itself over 3 s, the cursor in the editor and out of it:
    // on SwiftShader each costs the GPU process about as much as a frame that shows a key.
    let frames_at_rest = |browser: &mut cdp::Browser, click: bool| -> u64 {
        if click {
            input::click(browser, editor[0] as f32 + 60.0, editor[1] as f32 + 10.0);
        } else {
            input::press(browser, "Escape", "Escape", 27, 0);
        }
        let mut frames = || {
            let status = page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
            status["frames"].as_u64().expect("the status counts frames")
        };
        std::thread::sleep(Duration::from_secs(1));
        let before = frames();
        std::thread::sleep(Duration::from_secs(3));
        frames() - before
    };
    let idle_frames = [frames_at_rest(browser, true), frames_at_rest(browser, false)];
    let of = |edits: &[Edit], f: fn(&Edit) -> f64| edits.iter().map(f).collect::<Vec<_>>();
    let rest = shadelab_web::REST.as_secs_f64() * 1e3;
    println!(
        "Edit-to-pixels ({EDITS} edits after a pause, each a paste of the whole file once the page is idle; {EDITS} \
         last keys of a run: a paste of the valid text {:.0} ms p50 after one of half-typed code; {EDITS} valid keys \
         behind another):\n",
        quantile(&run_gaps, 0.5)
    );
    println!("| step | p50 | p95 |");
    println!("| --- | ---: | ---: |");
    row("**an edit after a pause until its pictures are on the canvas**", &of(&edits, |e| e.word));
    row("of which the wait for the frame that compiles it (no rest after a pause)", &of(&edits, Edit::wait));
    row("of which the compile (the scene's renderer)", &of(&edits, |e| e.compile));
    row("of which the draw (both pictures, encoded and submitted)", &of(&edits, |e| e.draw));
    row(
        "of which the rest: the GPU, the canvas, the frames between",
        &of(&edits, |e| e.word - e.wait() - e.compile - e.draw),
    );
    row("**the last key of a run until its pictures are on the canvas**", &of(&runs, |e| e.word));
    row("of which the wait for the frame that compiles it", &of(&runs, Edit::wait));
    row(
        &format!(
            "**a valid key {:.0} ms p50 behind another's, until its pictures are on the canvas**",
            quantile(&behind_gaps, 0.5)
        ),
        &of(&behinds, |e| e.word),
    );
    row(
        &format!(
            "of which the wait for the frame that compiles it (the other's pictures shown, or the rest of {rest:.0} ms)"
        ),
        &of(&behinds, Edit::wait),
    );
    row(
        &format!(
            "the floor, in the same run: a redraw with no compile (the depth-map key, back to the scene; \
             {} of {EDITS} with the word before the next key)",
            redraws.len()
        ),
        &redraws,
    );
    let seen = |times: &[f64]| -> Vec<f64> { times.iter().copied().filter(|t| !t.is_nan()).collect() };
    let run_pixels = of(&runs, |e| e.shown);
    let (edits_seen, runs_seen, redraws_seen) = (seen(&edit_pixels), seen(&run_pixels), seen(&redraw_pixels));
    println!(
        "\nThe same steps until the compositor showed the student's new picture (the screencast's frames; \
         not seen within 30 s: {} edits, {} last keys, {} redraws):\n",
        edit_pixels.len() - edits_seen.len(),
        run_pixels.len() - runs_seen.len(),
        redraw_pixels.len() - redraws_seen.len()
    );
    println!("| step | p50 | p95 |");
    println!("| --- | ---: | ---: |");
    row("**an edit after a pause until its picture is shown**", &edits_seen);
    row("**the last key of a run until its picture is shown**", &runs_seen);
    row("the floor: the redraw with no compile until it is shown", &redraws_seen);
    row("a redraw at a key 0-300 ms after the last picture was shown, until it is shown", &seen(&busy_pixels));
    // Per edit, what it cost beyond the redraw that followed it: the editor's new text laid
    // out, the compile and the new pipelines, less the reference's picture, which an edit does
    // not draw again (the redraw draws both).
    let beyond = |edits: &[Edit]| -> Vec<f64> {
        seen(&edits.iter().zip(&redraw_pixels).map(|(e, r)| e.shown - r).collect::<Vec<_>>())
    };
    row(
        "an edit after a pause beyond the floor (the editor's text laid out, the compile, the new pipelines; \
         the reference's picture not drawn again)",
        &beyond(&edits),
    );
    row("the last key of a run beyond the floor", &beyond(&runs));
    println!(
        "\nThe frames an idle page drew by itself in 3 s: {} with the cursor in the editor, {} with it out.",
        idle_frames[0], idle_frames[1]
    );

    // The browser's own floor, last: a bare WebGPU canvas redrawn at a key.
    browser.call("Page.stopScreencast", json!({}));
    std::fs::write(hosted.work.join("site").join("floor.html"), FLOOR_PAGE).expect("the floor page written");
    browser.navigate(&format!("{base}floor.html"));
    poll(browser, "the floor page", "window.floorReady === true ? true : null", Duration::from_secs(60));
    let canvas = browser
        .evaluate("(() => { const r = document.getElementById('c').getBoundingClientRect(); return [r.x, r.y, r.width, r.height]; })()");
    let canvas = [0, 1, 2, 3].map(|i| canvas[i].as_f64().expect("the canvas's place"));
    let origin = browser.evaluate("performance.timeOrigin").as_f64().expect("the page's time origin");
    let mut screen = Screen::start(browser);
    let mut bare = Vec::new();
    for _ in 0..EDITS {
        screen.catch_up(browser);
        let t0 = browser.evaluate("performance.now()").as_f64().expect("the page's clock");
        input::press(browser, "t", "KeyT", 84, 0);
        bare.extend(screen.changed(browser, canvas, Duration::from_secs(30)).map(|t| t - origin - t0));
        // The next key once this frame is surely swapped in.
        std::thread::sleep(Duration::from_millis(300));
    }
    println!(
        "\nThe browser's own floor, in the same run: a bare page that clears a WebGPU canvas of 480x360 to another grey at a key \
         ({} of {EDITS} seen within 30 s):\n",
        bare.len()
    );
    println!("| step | p50 | p95 |");
    println!("| --- | ---: | ---: |");
    row("a key until the canvas's new grey is shown", &bare);
    hosted.close();
}
