//! Frame time of the web build in headless Chromium on SwiftShader (`?bench`), beside the
//! original WebGL lab's in the same browser: its own code (JKU-ICG/cg_lab_2021, MIT), each
//! frame's `render` until a pixel of it is read back (which waits for the drawing; Chromium's
//! `gl.finish` returns at once), the median of [`ORIGINAL_FRAMES`] after a warm-up, in a canvas
//! of each size with the context's antialiasing on or off. Builds the site first,
//! as the browser test does.
//!
//! Ratios hold only within one run (the machine's speed moves from day to day): with
//! `SHADELAB_ORIGINAL_LAB` naming a checkout of that repository (kept outside this one), the
//! original is timed in the same browser session right before the page; without it, the
//! figures recorded on [`RECORDED_ON`] are printed beside the page's, and the ratio with them
//! says less.
//!
//! `SHADELAB_ORIGINAL_LAB=~/cg_lab_2021 cargo bench -p shadelab-web --bench page_frame`

// The browser test's driver, the page's status and the server (the test's input helpers are
// its own).
#[path = "../tests/browser/cdp.rs"]
#[expect(dead_code, reason = "the bench times the page on WebGPU only")]
mod cdp;
#[path = "../tests/browser/page.rs"]
mod page;
#[path = "../tests/browser/serve.rs"]
mod serve;

mod hosted;

use serde_json::json;
use std::time::{Duration, Instant};

/// When [`RECORDED`] was measured (2-core AMD EPYC, Chromium 156 headless, SwiftShader).
const RECORDED_ON: &str = "2026-12-24";

/// The original lab's frame in this browser as last recorded: (lab, size, MSAA, ms).
const RECORDED: [(&str, u32, bool, f64); 8] = [
    ("shadow", 512, true, 92.2),
    ("shadow", 512, false, 47.8),
    ("shadow", 1024, true, 163.5),
    ("shadow", 1024, false, 110.4),
    ("envmap", 512, true, 33.8),
    ("envmap", 512, false, 18.7),
    ("envmap", 1024, true, 85.7),
    ("envmap", 1024, false, 51.7),
];

/// Frames of the original timed after [`ORIGINAL_WARM_UP`] (its first ones compile).
const ORIGINAL_FRAMES: usize = 60;
const ORIGINAL_WARM_UP: usize = 10;

fn main() {
    let mut hosted = hosted::Hosted::open("page-bench");
    let base = hosted.base.clone();
    let browser = &mut hosted.browser;
    let checkout = std::env::var_os("SHADELAB_ORIGINAL_LAB").map(std::path::PathBuf::from);
    let original: Vec<(&str, u32, bool, f64)> = match &checkout {
        Some(checkout) => {
            println!("the original lab: {}, timed now in this browser\n", checkout.display());
            let served = serve::serve(checkout);
            let mut timed = Vec::new();
            for &(lab, size, msaa, _) in &RECORDED {
                timed.push((lab, size, msaa, time_original(browser, &served, lab, size, msaa)));
            }
            timed
        }
        None => {
            println!(
                "the original lab: its figures recorded on {RECORDED_ON} (set SHADELAB_ORIGINAL_LAB to a checkout \
                 of JKU-ICG/cg_lab_2021 to time it in this run)\n"
            );
            RECORDED.to_vec()
        }
    };
    println!(
        "| lab | size | MSAA | shadelab in the page, a frame | batch of 2 | batch of 12 | the original | ratio | \
         GPU timestamps, the light moving | the light held (the shadow map kept) |"
    );
    println!("| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for lab in ["shadow", "envmap"] {
        browser.navigate(&format!("{base}?bench&lab={lab}"));
        let done = page::wait_within(browser, &format!("the {lab} bench finished"), Duration::from_secs(600), |s| {
            s["bench"][2] == true && s["lab"] == lab
        });
        let bench = &done["bench"];
        assert!(bench[1].is_null(), "the {lab} bench failed: {}; console:\n{}", bench[1], browser.console.join("\n"));
        for timing in bench[0].as_array().expect("timings") {
            let (size, msaa) = (timing["size"].as_u64().unwrap() as u32, timing["msaa"].as_bool().unwrap());
            let median = timing["frame_ms"].as_f64().unwrap();
            let original = original.iter().find(|o| o.0 == lab && o.1 == size && o.2 == msaa).map(|o| o.3);
            let stamped = |key: &str| timing[key].as_f64().map_or("-".into(), |ms| format!("{ms:.1} ms"));
            println!(
                "| {lab} | {size}² | {} | {median:.1} ms | {:.0} ms | {:.0} ms | {} | {} | {} | {} |",
                if msaa { "4x" } else { "off" },
                timing["short_batch_ms"].as_f64().unwrap(),
                timing["long_batch_ms"].as_f64().unwrap(),
                original.map_or("-".into(), |o| format!("{o:.1} ms")),
                original.map_or("-".into(), |o| format!("{:.2}", median / o)),
                stamped("gpu_ms"),
                stamped("gpu_still_ms"),
            );
        }
    }
    hosted.close();
}

/// Times the original `lab` (served at `served`, the checkout's root) in a `size`² canvas,
/// antialiased or not: the median of its frames' `render` and a pixel's readback, in
/// milliseconds.
/// A script the browser runs before the lab's own sizes the canvas and chooses antialiasing
/// when the lab makes its context, and wraps the lab's `render` (a global function, which it
/// asks for again each frame) to time it.
fn time_original(browser: &mut cdp::Browser, served: &str, lab: &str, size: u32, msaa: bool) -> f64 {
    let folder = match lab {
        "shadow" => "06_shadow_mapping",
        "envmap" => "06_environment_mapping",
        other => panic!("the original has no {other} lab"),
    };
    let source = ORIGINAL_TIMER.replace("SIZE", &size.to_string()).replace("MSAA", &msaa.to_string());
    let added = browser.call("Page.addScriptToEvaluateOnNewDocument", json!({ "source": source }));
    browser.navigate(&format!("{served}{folder}/index.html"));
    let wanted = ORIGINAL_WARM_UP + ORIGINAL_FRAMES;
    let started = Instant::now();
    let times = loop {
        let times = browser.evaluate("JSON.stringify(window.shadelabOriginal ?? null)");
        let times: Option<Vec<f64>> = times.as_str().and_then(|t| serde_json::from_str(t).ok()).flatten();
        if times.as_ref().is_some_and(|t| t.len() >= wanted) {
            break times.unwrap_or_default();
        }
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "the original {lab} lab drew {} of {wanted} frames in 300 s; console:\n{}",
            times.map_or(0, |t| t.len()),
            browser.console.join("\n")
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    browser.call("Page.removeScriptToEvaluateOnNewDocument", json!({ "identifier": added["identifier"] }));
    let mut timed = times[ORIGINAL_WARM_UP..wanted].to_vec();
    timed.sort_by(f64::total_cmp);
    timed[timed.len() / 2]
}

/// Run in the original's page before its own scripts: `SIZE` and `MSAA` are put in.
const ORIGINAL_TIMER: &str = "(() => {
  const getContext = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (kind, options) {
    // The lab sizes its canvas to the canvas's CSS size each frame.
    this.style.width = 'SIZEpx';
    this.style.height = 'SIZEpx';
    this.width = SIZE;
    this.height = SIZE;
    return getContext.call(this, kind, Object.assign({}, options, { antialias: MSAA }));
  };
  window.shadelabOriginal = [];
  const pixel = new Uint8Array(4);
  addEventListener('DOMContentLoaded', () => {
    const render = window.render;
    window.render = function (time) {
      const start = performance.now();
      render(time);
      // Reading a pixel back waits for the frame's drawing (Chromium's finish() does not).
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      window.shadelabOriginal.push(performance.now() - start);
    };
  });
})()";
