//! What a student waits for in the web build, in headless Chromium on SwiftShader: the time to
//! the first picture after opening the page (the wasm fetched and started, the bundle
//! fetched, the lab compiled, the first frame on the canvas), and edit-to-pixels (an edit
//! that makes valid code, here a paste into the editor, until the new pictures are on the
//! canvas, the rest the editor waits for before it compiles included), each as p50 and p95
//! with its breakdown. Beside each edit, in the same run, its floor: a redraw that compiles
//! nothing (a fly-camera key), which pays the draw, the GPU and the browser's late word that
//! the GPU is done (`onSubmittedWorkDone`, the signal the page has that the canvas shows a
//! frame) but no compile. Builds the site first, as the browser test does.
//!
//! Every time is the page's own clock (`performance.now()`, from the navigation's start): the
//! page stamps each status it publishes, and a listener in the page keeps the first status
//! that shows each step, so how often the bench looks does not change what it measures. Each
//! load starts from a blank page (the last one's teardown is not counted); an edit is made
//! once the page is idle (the live verdicts of the last one are in).
//!
//! `cargo bench -p shadelab-web --bench page_latency`

// The browser test's driver, input, the page's status and the server.
#[path = "../tests/browser/cdp.rs"]
#[expect(dead_code, reason = "the bench drives the page on WebGPU only")]
mod cdp;
#[path = "../tests/browser/input.rs"]
#[expect(dead_code, reason = "the bench clicks, types and holds keys only")]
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
/// that shows it; and for an edit being watched (`shadelabWatch`), the first status showing
/// its pictures.
const RECORDER: &str = "window.shadelabFirst = {};
addEventListener('shadelabstatus', () => {
  let s;
  try { s = JSON.parse(window.shadelabStatus); } catch (e) { return; }
  const first = window.shadelabFirst;
  if (first.ready === undefined && s.state === 'ready') first.ready = s.now_ms;
  if (first.shown === undefined && s.shown >= 1) { first.shown = s.now_ms; first.compile_ms = s.compile_ms; }
  const watch = window.shadelabWatch;
  const drawn = watch && (watch.compiles !== undefined
    ? s.compiles > watch.compiles && s.drawn_compile === s.compiles
    : s.draws > watch.draws);
  if (drawn && watch.hit === undefined && s.shown >= s.draws) {
    watch.hit = s.now_ms; watch.compile_ms = s.compile_ms; watch.draw_ms = s.draw_ms;
  }
});";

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

/// The `q` quantile (0 to 1) of `values`, the nearest rank.
fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len()) - 1]
}

fn row(what: &str, values: &[f64]) {
    println!("| {what} | {:.0} ms | {:.0} ms |", quantile(values, 0.5), quantile(values, 0.95));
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

    // Edit-to-pixels: the open file's text replaced by a paste (alternately with and without
    // a trailing line break: valid code each time), once the page is idle.
    let idle =
        |s: &Value| s["state"] == "ready" && s["checking"] == false && s["shown"].as_u64() >= s["draws"].as_u64();
    let status = page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
    let editor = status["editor"]
        .as_array()
        .expect("the editor's place")
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect::<Vec<_>>();
    let mut edits = Vec::new();
    let mut redraws = Vec::new();
    let watched = |browser: &mut cdp::Browser, what: &str| -> Value {
        poll(
            browser,
            what,
            "window.shadelabWatch && window.shadelabWatch.hit !== undefined ? window.shadelabWatch : null",
            Duration::from_secs(120),
        )
    };
    let handout = {
        let name = status["open_file"][0].as_str().expect("an open file").to_owned();
        let lab = status["lab"].as_str().expect("a lab").to_owned();
        std::fs::read_to_string(root.join("shaders").join(lab).join(name)).expect("the handout's file")
    };
    for i in 1..=EDITS {
        let status = page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
        input::click(browser, editor[0] as f32 + 60.0, editor[1] as f32 + 10.0);
        input::press(browser, "a", "KeyA", 65, 2);
        let text = if i % 2 == 1 { format!("{handout}\n") } else { handout.clone() };
        let text = serde_json::to_string(&text).expect("JSON");
        browser.evaluate(&format!(
            "(() => {{ window.shadelabWatch = {{ compiles: {}, t0: performance.now() }};
               const data = new DataTransfer(); data.setData('text/plain', {text});
               document.dispatchEvent(new ClipboardEvent('paste', {{ clipboardData: data, bubbles: true }})); }})()",
            status["compiles"]
        ));
        let watch = watched(browser, "the edit's pictures");
        let total = watch["hit"].as_f64().unwrap() - watch["t0"].as_f64().unwrap();
        edits.push([total, watch["compile_ms"].as_f64().unwrap(), watch["draw_ms"].as_f64().unwrap()]);

        // The floor: out of the editor, a fly-camera key held for two of the page's frames.
        page::wait_within(browser, "the page idle", Duration::from_secs(300), idle);
        input::press(browser, "Escape", "Escape", 27, 0);
        let (key, code, key_code) = if i % 2 == 1 { ("d", "KeyD", 68) } else { ("a", "KeyA", 65) };
        browser.evaluate(
            "window.shadelabWatch = { draws: JSON.parse(window.shadelabStatus).draws, t0: performance.now() }",
        );
        input::hold(browser, key, code, key_code, 2);
        let watch = watched(browser, "the moved camera's pictures");
        redraws.push(watch["hit"].as_f64().unwrap() - watch["t0"].as_f64().unwrap());
    }
    let rest = shadelab_web::REST.as_secs_f64() * 1e3;
    let others: Vec<f64> = edits.iter().map(|e| e[0] - rest - e[1] - e[2]).collect();
    println!("Edit-to-pixels ({EDITS} edits, each a paste of the whole file once the page is idle):\n");
    println!("| step | p50 | p95 |");
    println!("| --- | ---: | ---: |");
    row("**the edit until its pictures are on the canvas**", &edits.iter().map(|e| e[0]).collect::<Vec<_>>());
    println!("| of which the rest the editor waits for | {rest:.0} ms | {rest:.0} ms |");
    row("of which the compile (every scene's renderer)", &edits.iter().map(|e| e[1]).collect::<Vec<_>>());
    row("of which the draw (both pictures, encoded and submitted)", &edits.iter().map(|e| e[2]).collect::<Vec<_>>());
    row("of which the rest: the GPU, the canvas, the frames between", &others);
    row("the floor, in the same run: a redraw with no compile (a fly-camera key)", &redraws);
    hosted.close();
}
