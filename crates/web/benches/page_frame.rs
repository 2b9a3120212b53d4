//! Frame time of the web build in headless Chromium on SwiftShader (`?bench`), beside the
//! original WebGL lab's in the same browser on this kind of machine (its own code, render up
//! to `gl.finish`, median, measured on this kind of machine before). Builds the site
//! first, as the browser test does.
//!
//! `cargo bench -p shadelab-web --bench page_frame`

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

use std::time::Duration;

/// The original lab's frame in this browser: (lab, size, MSAA, ms).
const ORIGINAL: [(&str, u32, bool, f64); 8] = [
    ("shadow", 512, true, 49.3),
    ("shadow", 512, false, 38.3),
    ("shadow", 1024, true, 103.8),
    ("shadow", 1024, false, 80.0),
    ("envmap", 512, true, 22.6),
    ("envmap", 512, false, 11.6),
    ("envmap", 1024, true, 53.7),
    ("envmap", 1024, false, 30.4),
];

fn main() {
    let mut hosted = hosted::Hosted::open("page-bench");
    let base = hosted.base.clone();
    let browser = &mut hosted.browser;
    println!("| lab | size | MSAA | shadelab in the page, a frame | batch of 2 | batch of 12 | the original | ratio |");
    println!("| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: |");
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
            let original = ORIGINAL.iter().find(|o| o.0 == lab && o.1 == size && o.2 == msaa).map(|o| o.3);
            println!(
                "| {lab} | {size}² | {} | {median:.1} ms | {:.0} ms | {:.0} ms | {} | {} |",
                if msaa { "4x" } else { "off" },
                timing["short_batch_ms"].as_f64().unwrap(),
                timing["long_batch_ms"].as_f64().unwrap(),
                original.map_or("-".into(), |o| format!("{o:.1} ms")),
                original.map_or("-".into(), |o| format!("{:.2}", median / o)),
            );
        }
    }
    hosted.close();
}
