//! The web build in a real browser: Chromium headless on SwiftShader's WebGPU, driven through
//! the DevTools protocol. The site is built first (`site.rs`, laid out as `./dev site` lays it
//! out), so the page under test is the code under test. Everything is judged in one page
//! session, reloaded only where a reload is the behaviour under test.

mod cdp;
mod input;
mod page;
mod serve;
mod site;

use cdp::{Browser, Graphics};
use input::{click, next_frame, paste, press};
use serde_json::Value;
use shadelab_grade::manifest::{LoadedTask, Output, load_tasks};
use shadelab_grade::metric::flip_pictures;
use shadelab_render::{Gpu, Lab, RenderRequest, Renderer, Scene, View};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The page's time at start and its pictures' size (see the app).
const START_TIME: f64 = 2.0;
const PICTURE: [u32; 2] = [480, 360];

fn root() -> PathBuf {
    shadelab_render::workspace_root()
}

/// One browser test at a time: each drives a Chromium on SwiftShader while the native renderer
/// works beside it, and on two cores side by side they would starve each other's waits.
fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    static BROWSER: std::sync::Mutex<()> = std::sync::Mutex::new(());
    BROWSER.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A test's scratch folder (its site, the browser's profile), removed when the test ends, failed
/// tests included: a profile and a site are tens of megabytes each, and the disk is shared.
/// Declared before the browser, it is dropped after it, once Chromium has let go of the profile.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("shadelab-browser-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("a temp folder");
        Self(dir)
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The page's status once `ready` holds of it.
fn wait_for(browser: &mut Browser, what: &str, ready: impl Fn(&Value) -> bool) -> Value {
    page::wait_within(browser, what, Duration::from_secs(60), ready)
}

/// The status once `ready` and the window's controls lie where they lay a frame before (a
/// status's places are those its frame drew, before that frame's news changed the state).
fn settled(browser: &mut Browser, what: &str, ready: impl Fn(&Value) -> bool) -> Value {
    let places = |s: &Value| [&s["check_button"], &s["parameter_controls"], &s["view_links"]].map(Value::to_string);
    let mut last = wait_for(browser, what, &ready);
    loop {
        next_frame(browser);
        let now = wait_for(browser, what, &ready);
        if places(&now) == places(&last) {
            return now;
        }
        last = now;
    }
}

fn number(status: &Value, key: &str) -> u64 {
    status[key].as_u64().unwrap_or(0)
}

/// The pictures on the canvas are of the latest compile: drawn after it, and that frame done
/// by the GPU.
fn on_screen(status: &Value) -> bool {
    status["state"] == "ready"
        && number(status, "draws") >= 1
        && number(status, "drawn_compile") == number(status, "compiles")
        && number(status, "shown") >= number(status, "draws")
}

fn compiled_clean(status: &Value) -> bool {
    status["diagnostics"].as_array().is_some_and(Vec::is_empty)
}

/// Waits for the edit compiled after `compiles` compiles, without errors, and its pictures on
/// the canvas.
fn wait_drawn(browser: &mut Browser, what: &str, compiles: u64) -> Value {
    wait_for(browser, what, |s| number(s, "compiles") > compiles && compiled_clean(s) && on_screen(s))
}

fn rect(status: &Value, list: &str, name: &str) -> [f32; 4] {
    let entry = status[list].as_array().and_then(|l| l.iter().find(|e| e[0] == name));
    let r = entry.unwrap_or_else(|| panic!("the page shows no {name} in {list}: {status}"));
    rect_of(&r[1])
}

fn rect_of(r: &Value) -> [f32; 4] {
    let r = r.as_array().unwrap_or_else(|| panic!("a rectangle, not {r}"));
    [0, 1, 2, 3].map(|i| r[i].as_f64().expect("a number") as f32)
}

fn click_centre(browser: &mut Browser, r: [f32; 4]) {
    click(browser, r[0] + r[2] / 2.0, r[1] + r[3] / 2.0);
}

/// The picture at `r` in `shot`, moved by `offset` pixels.
fn crop(shot: &image::RgbaImage, r: [f32; 4], offset: [i32; 2]) -> image::RgbaImage {
    let at = |v: f32, d: i32| (v.round() as i32 + d).max(0) as u32;
    image::imageops::crop_imm(shot, at(r[0], offset[0]), at(r[1], offset[1]), PICTURE[0], PICTURE[1]).to_image()
}

/// Where in `shot` near `r` the picture `like` lies: the page's layout may place an image a
/// pixel from where its rectangle says (rounding to the canvas's pixels), which is not what
/// the test is about, so the offset within 2 pixels that matches best is used.
fn alignment(shot: &image::RgbaImage, r: [f32; 4], like: &image::RgbaImage) -> [i32; 2] {
    let mut best = ([0, 0], u64::MAX);
    for dy in -2..=2 {
        for dx in -2..=2 {
            let candidate = crop(shot, r, [dx, dy]);
            let distance: u64 = candidate
                .pixels()
                .zip(like.pixels())
                .step_by(7)
                .map(|(a, b)| (0..3).map(|c| u64::from(a[c].abs_diff(b[c]))).sum::<u64>())
                .sum();
            if distance < best.1 {
                best = ([dx, dy], distance);
            }
        }
    }
    best.0
}

fn pixel_distance(a: &image::Rgba<u8>, b: &image::Rgba<u8>) -> u32 {
    (0..3).map(|c| u32::from(a[c].abs_diff(b[c]))).sum()
}

/// The lab's reference shadow term as the native renderer draws it: the view where the
/// handout's always-lit placeholder differs everywhere a shadow falls (in the lit picture the
/// missing shadow is dark on a dark floor, too faint to tell by the picture alone).
fn native_reference() -> image::RgbaImage {
    let root = root();
    let scene = Scene::load(&root.join("tasks/scenes/shadow.json")).expect("the shadow scene");
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe)");
    let mut renderer = Renderer::new(&gpu, scene.clone(), &root.join("assets")).expect("a renderer");
    renderer.load_shaders(&root.join("solutions")).expect("the reference compiles");
    let mut request = RenderRequest::new(&scene, PICTURE[0], PICTURE[1], START_TIME);
    request.view = View::ShadowTerm;
    renderer.render(&request).expect("a frame").image.to_rgba8()
}

/// Whether the page's picture `shown` passes for `native` by the grader's own test of a final
/// picture (FLIP per pixel, the share of pixels over the limit and the mean), with what it
/// measured.
fn same_picture(native: &image::RgbaImage, shown: &image::RgbaImage) -> (bool, String) {
    let tolerance = Output::Final.default_tolerance();
    let difference = flip_pictures(native, shown);
    let over = difference.errors.iter().filter(|&&e| e > tolerance.pixel).count() as f32;
    let fraction = over / difference.errors.len() as f32;
    let mean = difference.mean();
    let same = fraction <= tolerance.fraction && mean <= tolerance.mean;
    (same, format!("mean FLIP {mean:.5}, {:.3}% of pixels over {}", fraction * 100.0, tolerance.pixel))
}

/// The files of the lab of `tasks` (all in one lab) as the test types them: the reference's,
/// with the first known mistake of each of `tasks` in place of that task's functions.
fn with_mistakes(tasks: &[&str]) -> Vec<(String, String)> {
    use shadelab_grade::mutation::Expect;
    use shadelab_grade::reference::Reference;
    use shadelab_render::shader::NamedText;
    let root = root();
    let reference = Reference::open(&root).expect("the reference");
    let all = load_tasks(&root.join("tasks")).expect("the tasks");
    let task = |id: &str| all.iter().find(|t| t.task.id == id).expect("the task");
    let lab = task(tasks[0]).lab();
    let mut set = reference.lab(lab).expect("the reference loads");
    for &id in tasks {
        let loaded = task(id);
        let mistakes = reference.mutations(id).expect("the mutations");
        let mistake = mistakes.iter().find(|m| matches!(m.expect, Expect::Wrong { .. })).expect("a known mistake");
        let file = [NamedText { name: &loaded.task.file, text: &mistake.text }];
        set = shadelab_grade::check::splice(&set, lab, loaded, &file, None).expect("the mistake splices");
    }
    lab.files().iter().map(|&name| (name.to_owned(), set.get(name).expect("the lab's file").text.clone())).collect()
}

/// The native grader's verdict on each task of `lab` on its public views for `files` (the lab's),
/// and its hint for `task`.
fn native_verdicts(lab: &str, files: &[(String, String)], task: &str) -> Verdicts {
    let root = root();
    let submission = Scratch::new(&format!("submission-{lab}-{task}"));
    std::fs::create_dir_all(submission.join(lab)).unwrap();
    for (name, text) in files {
        std::fs::write(submission.join(lab).join(name), text).unwrap();
    }
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe)");
    let mut grader = shadelab_grade::Grader::new(&gpu, &root).expect("the grader");
    let only = grader.tasks().iter().filter(|t| t.lab().name() == lab).map(|t| t.task.id.clone()).collect();
    let options = shadelab_grade::GradeOptions { only, skip_hints: false, skip_combined: true, ..Default::default() };
    let report = grader.grade(&shadelab_grade::Submission::open(&submission).unwrap(), &options);
    let verdicts = report.tasks.iter().map(|t| (t.id.clone(), t.verdict().as_str().to_owned())).collect();
    let hints = report.tasks.iter().find(|t| t.id == task).map(|t| t.hint_lines()).unwrap_or_default();
    (verdicts, hints)
}

/// Verdicts by task id, and the hint lines of one task.
type Verdicts = (Vec<(String, String)>, Vec<String>);

/// What the docs promise for `lab`'s tasks: those in `failing` fail and the rest pass, in the
/// page's order (by id).
fn expected_verdicts(tasks: &[LoadedTask], lab: &str, failing: &[&str]) -> Vec<(String, String)> {
    let mut expected: Vec<(String, String)> = tasks
        .iter()
        .filter(|t| t.lab().name() == lab)
        .map(|t| {
            let verdict = if failing.contains(&t.task.id.as_str()) { "fail" } else { "pass" };
            (t.task.id.clone(), verdict.to_owned())
        })
        .collect();
    expected.sort();
    expected
}

/// The mean FLIP error the page's difference view shows for the pictures drawn now; the page is
/// left side by side again.
fn difference(browser: &mut Browser, status: &Value) -> f64 {
    click_centre(browser, rect(status, "compare", "Difference"));
    let shown = wait_for(browser, "the difference", |s| s["difference"][1] == s["draws"]);
    click_centre(browser, rect(&shown, "compare", "Side by side"));
    wait_for(browser, "side by side", |s| s["pictures"].as_array().is_some_and(|p| p.len() == 2));
    shown["difference"][0].as_f64().expect("a number")
}

/// Switches to the shadow-term view and waits for its pictures on the canvas.
fn shadow_term(browser: &mut Browser, status: &Value) -> Value {
    let draws = number(status, "draws");
    click_centre(browser, rect(status, "views", View::ShadowTerm.label()));
    wait_for(browser, "the shadow term", |s| number(s, "draws") > draws && on_screen(s))
}

/// The docs' pictures of the page: `SHADELAB_WEB_SCREENSHOTS=docs/images` writes them there.
/// A frame in which nothing changed (the pointer moved onto the reference's picture, and egui's
/// frame after that) paints the window's panels of text from copies: the toolbar and the tasks
/// at least (the pictures' panel never is).
fn panels_from_copies(browser: &mut Browser, status: &Value) {
    let [x, y, w, h] = rect(status, "pictures", "reference");
    input::hover(browser, [x + w / 2.0, y + h / 2.0]);
    wait_for(browser, "the panels painted from copies", |s| s["still"].as_u64().is_some_and(|n| n >= 2));
}

fn save_screenshot(shot: &image::RgbaImage, name: &str) {
    if let Some(folder) = std::env::var_os("SHADELAB_WEB_SCREENSHOTS") {
        // Relative to the workspace (tests run in the crate's folder).
        shot.save(root().join(folder).join(name)).expect("the screenshot is written");
    }
}

/// Replaces the open file's whole text with `text`, as a student pasting it would, and waits
/// until the editor holds it.
fn replace_text(browser: &mut Browser, status: &Value, text: &str) {
    let editor = rect_of(&status["editor"]);
    click(browser, editor[0] + 60.0, editor[1] + 10.0);
    press(browser, "a", "KeyA", 65, 2);
    paste(browser, text);
    wait_for(browser, "the pasted text in the editor", |s| s["open_file"][1] == text.len());
}

/// The wipe's caption is drawn over its top rows, which are left out of the comparisons.
const CAPTION_ROWS: u32 = 26;

/// The wipe as it should look with its line at `line` pixels: the student's picture left of
/// it, the reference's right.
fn wipe_model(yours: &image::RgbaImage, reference: &image::RgbaImage, line: f32) -> image::RgbaImage {
    image::RgbaImage::from_fn(PICTURE[0], PICTURE[1], |x, y| {
        *if (x as f32 + 0.5) < line { yours } else { reference }.get_pixel(x, y)
    })
}

/// Which picture each column of the wipe shows, where the student's and the reference's
/// differ: `Some(true)` the student's, `Some(false)` the reference's (each judged by the
/// pixels of the column where the two differ, nine in ten of them closer to one), `None`
/// neither or the pictures alike there.
fn wipe_columns(wipe: &image::RgbaImage, yours: &image::RgbaImage, reference: &image::RgbaImage) -> Vec<Option<bool>> {
    (0..PICTURE[0])
        .map(|x| {
            let (mut differing, mut as_yours, mut as_reference) = (0, 0, 0);
            for y in CAPTION_ROWS..PICTURE[1] {
                let [w, a, b] = [wipe, yours, reference].map(|p| p.get_pixel(x, y));
                if pixel_distance(a, b) < 60 {
                    continue;
                }
                differing += 1;
                let (to_yours, to_reference) = (pixel_distance(w, a), pixel_distance(w, b));
                if to_yours * 4 < to_reference {
                    as_yours += 1;
                } else if to_reference * 4 < to_yours {
                    as_reference += 1;
                }
            }
            if differing < 8 {
                None
            } else if as_yours * 10 >= differing * 9 {
                Some(true)
            } else if as_reference * 10 >= differing * 9 {
                Some(false)
            } else {
                None
            }
        })
        .collect()
}

/// Checks the wipe in `shot` against the student's and the reference's pictures: the
/// student's left of the line at `split` (0 to 1 of the width), the reference's right of it;
/// a column within 3 pixels of the line may show either, or the line. The columns that tell
/// the pictures apart, by side.
fn check_wipe(
    shot: &image::RgbaImage,
    status: &Value,
    offset: [i32; 2],
    yours: &image::RgbaImage,
    reference: &image::RgbaImage,
) -> (usize, usize) {
    let wipe = &status["wipe"];
    let split = wipe[1].as_f64().expect("the wipe's line") as f32;
    let line = split * PICTURE[0] as f32;
    let shown = crop(shot, rect_of(&wipe[0]), offset);
    let columns = wipe_columns(&shown, yours, reference);
    let (mut left, mut right) = (0, 0);
    for (x, side) in columns.iter().enumerate() {
        let x = x as f32 + 0.5;
        if (x - line).abs() <= 3.0 {
            continue;
        }
        let wanted = x < line;
        let shows = match side {
            Some(true) => "the student's picture",
            Some(false) => "the reference's picture",
            None if columns_differ(yours, reference, x as u32) => "neither picture",
            None => continue,
        };
        assert!(
            *side == Some(wanted),
            "the wipe with its line at {line:.0} px shows {shows} at column {x:.0}, which is {} the line",
            if wanted { "left of" } else { "right of" }
        );
        if wanted {
            left += 1;
        } else {
            right += 1;
        }
    }
    (left, right)
}

fn columns_differ(yours: &image::RgbaImage, reference: &image::RgbaImage, x: u32) -> bool {
    (CAPTION_ROWS..PICTURE[1])
        .filter(|&y| pixel_distance(yours.get_pixel(x, y), reference.get_pixel(x, y)) >= 60)
        .count()
        >= 8
}

/// The page's local storage at `key`.
fn stored(browser: &mut Browser, key: &str) -> Option<String> {
    let key = serde_json::to_string(key).expect("JSON");
    browser.evaluate(&format!("localStorage.getItem({key})")).as_str().map(str::to_owned)
}

/// Waits (a frame of the page's at a time) until `holds` holds of the page's storage at `key`.
fn wait_stored(browser: &mut Browser, what: &str, key: &str, holds: impl Fn(Option<&str>) -> bool) -> Option<String> {
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let value = stored(browser, key);
        if holds(value.as_deref()) {
            return value;
        }
        assert!(Instant::now() < deadline, "{what}: the page's storage holds {value:?} at {key}");
        next_frame(browser);
    }
}

/// Keeps the WebGPU devices the page asks for in `window.shadelabDevices`, so that the test can
/// lose one as a browser does; set up before each document's own scripts run.
const KEEP_DEVICES: &str = "if (window.GPUAdapter) {
  window.shadelabDevices = [];
  const request = GPUAdapter.prototype.requestDevice;
  GPUAdapter.prototype.requestDevice = async function (...args) {
    const device = await request.apply(this, args);
    window.shadelabDevices.push(device);
    return device;
  };
}";

/// The page's notice of a lost device, once shown: its Reload button's rectangle, whether the
/// button is what is on top at its centre (a user sees and can click it), and the notice's text.
const DEVICE_LOST_NOTICE: &str = "(() => {
  const notice = document.getElementById('device-lost');
  const button = document.getElementById('reload');
  if (!notice || notice.hidden || !button) return null;
  const r = button.getBoundingClientRect();
  const top = document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2);
  return JSON.stringify([[r.x, r.y, r.width, r.height], top === button, notice.innerText]);
})()";

/// Types the environment lab's `files` into the open envmap.wgsl and runs Check: the status
/// with its verdicts.
fn envmap_check(browser: &mut Browser, status: &Value, files: &[(String, String)]) -> Value {
    let compiles = number(status, "compiles");
    replace_text(browser, status, &files[0].1);
    let status = wait_drawn(browser, "the mistake compiled", compiles);
    click_centre(browser, rect_of(&status["check_button"]));
    page::wait_within(browser, "the environment lab's verdicts", Duration::from_secs(300), |s| {
        s["checking"] == false && s["reports"].as_array().is_some_and(|r| !r.is_empty())
    })
}

fn lab_files(lab: &str) -> &'static [&'static str] {
    Lab::from_name(lab).unwrap_or_else(|e| panic!("{e:?}")).files()
}

#[test]
fn the_page_draws_the_lab_marks_errors_at_their_line_checks_as_the_grader_does_and_keeps_edits() {
    let _one = one_at_a_time();
    let started = Instant::now();
    let phase = |what: &str| eprintln!("[{:6.1} s] {what}", started.elapsed().as_secs_f64());
    let root = root();
    let work = Scratch::new("site");
    let site = work.join("site");
    // What the native renderer and grader say, for the page to agree with, worked out while
    // the site builds and the page is driven; each is waited for where it is first needed.
    let native = std::thread::spawn(native_reference);
    let graded = std::thread::spawn(|| {
        let shadow = native_verdicts("shadow", &with_mistakes(&["shadow-2.3"]), "shadow-2.3");
        let envmap = native_verdicts("envmap", &with_mistakes(&["envmap-3.2"]), "envmap-3.2");
        let envmap_others = native_verdicts("envmap", &with_mistakes(&["envmap-3.1", "envmap-3.3"]), "envmap-3.1");
        (shadow, envmap, envmap_others)
    });
    site::build(&root, &site).unwrap_or_else(|e| panic!("the site was not built: {e}"));
    phase("site built");
    let native = native.join().expect("the native render");
    let tasks = load_tasks(&root.join("tasks")).expect("the tasks");
    let mistaken = with_mistakes(&["shadow-2.3"]);
    let envmap_mistaken = with_mistakes(&["envmap-3.2"]);
    let envmap_others = with_mistakes(&["envmap-3.1", "envmap-3.3"]);
    let solution = |file: &str| std::fs::read_to_string(root.join("solutions/shadow").join(file)).unwrap();
    let handout = |lab: &str, file: &str| std::fs::read_to_string(root.join("shaders").join(lab).join(file)).unwrap();

    let base = serve::serve(&site);
    let mut browser = Browser::start(&work.join("profile"), Graphics::WebGpu);
    browser.call("Page.addScriptToEvaluateOnNewDocument", serde_json::json!({ "source": KEEP_DEVICES }));
    let downloads = work.join("downloads");
    input::save_downloads(&mut browser, &downloads);
    browser.navigate(&base);

    // The reference draws the lab's picture.
    let status = wait_for(&mut browser, "the lab drawn", on_screen);
    phase("the page drawn");
    assert_eq!(status["lab"], "shadow", "the page opens on the shadow lab");
    let status = shadow_term(&mut browser, &status);
    let shot = browser.screenshot();
    let offset = alignment(&shot, rect(&status, "pictures", "reference"), &native);
    let reference = crop(&shot, rect(&status, "pictures", "reference"), offset);
    let handout_picture = crop(&shot, rect(&status, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&native, &reference);
    assert!(same, "the page's reference is not the lab's picture: {measured}");
    let (same, measured) = same_picture(&native, &handout_picture);
    assert!(!same, "the handout's picture should differ from the reference's: {measured}");
    panels_from_copies(&mut browser, &status);

    // The wipe: the student's picture left of the line and the reference's right of it, and
    // dragging the line moves where one gives way to the other.
    click_centre(&mut browser, rect(&status, "compare", "Wipe"));
    let wiped = wait_for(&mut browser, "the wipe", |s| s["wipe"].is_array());
    next_frame(&mut browser);
    let shot = browser.screenshot();
    let model = wipe_model(&handout_picture, &reference, wiped["wipe"][1].as_f64().unwrap() as f32 * PICTURE[0] as f32);
    let wipe_offset = alignment(&shot, rect_of(&wiped["wipe"][0]), &model);
    let before = check_wipe(&shot, &wiped, wipe_offset, &handout_picture, &reference);
    // The line moves 80 pixels towards the side with more columns that differ, so that the
    // columns it passes change sides.
    let wipe_rect = rect_of(&wiped["wipe"][0]);
    let line = wiped["wipe"][1].as_f64().unwrap() as f32 * PICTURE[0] as f32;
    let differing: Vec<u32> = (0..PICTURE[0]).filter(|&x| columns_differ(&handout_picture, &reference, x)).collect();
    let right_of_line = differing.iter().filter(|&&x| x as f32 > line).count();
    let towards = if right_of_line * 2 >= differing.len() { 1.0 } else { -1.0 };
    let target = (line + 80.0 * towards).clamp(4.0, PICTURE[0] as f32 - 4.0);
    let passed = differing.iter().filter(|&&x| (x as f32 - line).abs() > 3.0 && (x as f32 - target).abs() > 3.0);
    let passed = passed.filter(|&&x| (x as f32) < line.max(target) && (x as f32) > line.min(target)).count();
    assert!(passed >= 10, "the line's move from {line} to {target} passes only {passed} columns that differ");
    let y = wipe_rect[1] + wipe_rect[3] / 2.0;
    input::drag(&mut browser, [wipe_rect[0] + line, y], [wipe_rect[0] + target, y], 4.0);
    // The pointer leaves the picture, and with it the picture's tooltip.
    input::hover(&mut browser, [wipe_rect[0] + wipe_rect[2] / 2.0, wipe_rect[1] + wipe_rect[3] + 40.0]);
    let moved = wait_for(&mut browser, "the wipe's line moved", |s| {
        s["wipe"][1].as_f64().is_some_and(|split| (split as f32 * PICTURE[0] as f32 - target).abs() < 2.0)
    });
    next_frame(&mut browser);
    let after = check_wipe(&browser.screenshot(), &moved, wipe_offset, &handout_picture, &reference);
    eprintln!("the wipe: columns that tell the pictures apart, left and right of the line: {before:?}, then {after:?}");
    assert!(
        before.0 + after.0 > 0 && before.1 + after.1 > 0,
        "the wipe's columns show the pictures apart on one side only: {before:?}, {after:?}"
    );
    let handout_difference = difference(&mut browser, &wiped);
    assert!(handout_difference > 0.01, "the difference view shows no difference: mean FLIP {handout_difference}");
    phase("compare views");

    // The lab's keys outside the editor: W held for a few frames flies the camera forward (the
    // picture changes), R puts it back where the scene's camera stands.
    let status = wait_for(&mut browser, "side by side", on_screen);
    input::press(&mut browser, "Escape", "Escape", 27, 0);
    next_frame(&mut browser);
    // The reference's picture of the next draw after `status`'s, once it is on the canvas.
    let redrawn = |browser: &mut Browser, what: &str, status: &Value| {
        let draws = number(status, "draws");
        let drawn = wait_for(browser, what, |s| number(s, "draws") > draws && on_screen(s));
        next_frame(browser);
        let picture = crop(&browser.screenshot(), rect(&drawn, "pictures", "reference"), offset);
        (drawn, picture)
    };
    input::hold(&mut browser, "w", "KeyW", 87, 3);
    let (flown, moved) = redrawn(&mut browser, "the camera flown", &status);
    let (same, measured) = same_picture(&reference, &moved);
    assert!(!same, "W did not move the camera: {measured}");
    input::press(&mut browser, "r", "KeyR", 82, 0);
    let (_, again) = redrawn(&mut browser, "the camera back", &flown);
    let (same, measured) = same_picture(&reference, &again);
    assert!(same, "R did not put the camera back: {measured}");
    phase("the fly camera");

    let is_measured = |s: &Value| s["measurement"]["current"] == true && s["measurement"]["rmse"]["Ok"].is_array();
    let rmse = |s: &Value| -> [f64; 2] { serde_json::from_value(s["measurement"]["rmse"]["Ok"].clone()).unwrap() };
    // The parameters panel: a 256² shadow map redraws the reference's shadow term (both
    // pictures get the same parameters) and raises its error against exact visibility, and
    // reset brings the lab's picture back.
    let status = wait_for(&mut browser, "side by side", on_screen);
    click_centre(&mut browser, rect(&status, "parameter_controls", "panel"));
    let opened = wait_for(&mut browser, "the parameters", |s| {
        s["parameter_controls"].as_array().is_some_and(|c| c.iter().any(|c| c[0] == "shadow.map_size=256"))
    });
    click_centre(&mut browser, rect(&opened, "parameter_controls", "measure"));
    let lab_measured = wait_for(&mut browser, "the lab's map measured", is_measured);
    assert!(rmse(&lab_measured).iter().all(|e| e.is_finite() && *e > 0.0), "{}", lab_measured["measurement"]);
    // SwiftShader's WebGPU has timestamps: both frames timed.
    let timed: [f64; 2] = serde_json::from_value(lab_measured["measurement"]["frame_ms"].clone())
        .unwrap_or_else(|e| panic!("the frames are timed: {e}; {}", lab_measured["measurement"]));
    assert!(timed.iter().all(|t| *t > 0.0), "frame times {timed:?}");
    eprintln!("measured in the page, the shadow lab: {:?}, frames {timed:?} ms", rmse(&lab_measured));
    click_centre(&mut browser, rect(&opened, "parameter_controls", "shadow.map_size=256"));
    let (coarse, picture) = redrawn(&mut browser, "the 256² map", &opened);
    let frame = lab_measured["measurement"]["frame"].clone();
    let coarse_measured =
        wait_for(&mut browser, "the 256² map measured", |s| is_measured(s) && s["measurement"]["frame"] != frame);
    assert!(
        rmse(&coarse_measured)[1] > rmse(&lab_measured)[1],
        "the reference's visibility RMSE: {:?} at 256², {:?} at the lab's 1024²",
        rmse(&coarse_measured),
        rmse(&lab_measured)
    );
    let chosen: Vec<(String, f64)> = serde_json::from_value(coarse["parameters"].clone()).expect("the parameters");
    assert!(chosen.contains(&("shadow.map_size".to_owned(), 256.0)), "{chosen:?}");
    let (same, measured) = same_picture(&reference, &picture);
    assert!(!same, "the 256² map did not change the reference's shadow term: {measured}");
    click_centre(&mut browser, rect(&coarse, "parameter_controls", "reset"));
    let (reset, again) = redrawn(&mut browser, "the lab's values", &coarse);
    let (same, measured) = same_picture(&reference, &again);
    assert!(same, "reset did not bring the lab's picture back: {measured}");
    click_centre(&mut browser, rect(&reset, "parameter_controls", "measure"));
    let reset = wait_for(&mut browser, "measuring off", |s| s["measurement"].is_null());
    click_centre(&mut browser, rect(&reset, "parameter_controls", "panel"));
    phase("the parameters");

    // A saved view, kept in the browser (the reload further on finds it).
    let status = wait_for(&mut browser, "the panel closed", |s| {
        !s["parameter_controls"].as_array().is_some_and(|c| c.iter().any(|c| c[0] == "reset"))
    });
    click_centre(&mut browser, rect(&status, "view_links", "panel"));
    let opened = wait_for(&mut browser, "the views", |s| {
        s["view_links"].as_array().is_some_and(|c| c.iter().any(|c| c[0] == "save"))
    });
    click_centre(&mut browser, rect(&opened, "view_links", "save"));
    let saved = wait_for(&mut browser, "the view saved", |s| s["saved_views"].as_array().is_some_and(|v| v.len() == 1));
    let saved_views = saved["saved_views"].clone();
    click_centre(&mut browser, rect(&saved, "view_links", "panel"));
    wait_for(&mut browser, "the views closed", |s| {
        !s["view_links"].as_array().is_some_and(|c| c.iter().any(|c| c[0] == "save"))
    });
    phase("a saved view");

    // A broken edit is marked at its line, and the last good shader keeps drawing.
    let light = handout("shadow", "light.wgsl");
    let broken = format!("{light}\nfn broken() -> f32 {{ return undefined_name; }}\n");
    let broken_line = broken.lines().position(|l| l.starts_with("fn broken")).unwrap() as u64 + 1;
    let status = wait_for(&mut browser, "side by side", on_screen);
    let compiles = number(&status, "compiles");
    click_centre(&mut browser, rect(&status, "tabs", "light.wgsl"));
    replace_text(&mut browser, &status, &broken);
    let status = wait_for(&mut browser, "the error", |s| number(s, "compiles") > compiles && on_screen(s));
    let diagnostics = status["diagnostics"].as_array().cloned().unwrap_or_default();
    assert!(!diagnostics.is_empty(), "the broken edit compiled: {status}");
    assert!(diagnostics[0]["path"].as_str().unwrap().ends_with("light.wgsl"), "{status}");
    assert_eq!(diagnostics[0]["line"].as_u64(), Some(broken_line), "{status}");
    assert!(diagnostics[0]["message"].as_str().unwrap().contains("undefined_name"), "{status}");
    // The live verdicts, without a Check: every task of the lab, now that its files do not
    // compile.
    let live: Vec<(String, String)> = serde_json::from_value(status["reports"].clone()).expect("verdicts");
    let shadow_tasks: Vec<&LoadedTask> = tasks.iter().filter(|t| t.lab().name() == "shadow").collect();
    assert_eq!(live.len(), shadow_tasks.len(), "a live verdict for every task of the lab: {live:?}");
    assert!(live.iter().all(|(_, v)| v == "error"), "the live verdicts of a file that does not compile: {live:?}");
    let shot = browser.screenshot();
    save_screenshot(&shot, "web-error.png");
    let still = crop(&shot, rect(&status, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&handout_picture, &still);
    assert!(same, "the last good shader stopped drawing: {measured}");

    // The fix of light.wgsl (the reference's code, typed in) compiles.
    let compiles = number(&status, "compiles");
    replace_text(&mut browser, &status, &solution("light.wgsl"));
    let status = wait_drawn(&mut browser, "the fix of light.wgsl compiled", compiles);
    // The live verdicts of the fix, graded after its picture: the tasks of light.wgsl (the
    // reference's code now) pass, those of the handout's shadow.wgsl fail.
    let live = wait_for(&mut browser, "the live verdicts", |s| {
        s["checking"] == false && s["reports"].as_array().is_some_and(|r| r.len() == shadow_tasks.len())
    });
    let live: Vec<(String, String)> = serde_json::from_value(live["reports"].clone()).expect("verdicts");
    let wanted: Vec<(String, String)> = shadow_tasks
        .iter()
        .map(|t| (t.task.id.clone(), if t.task.file == "light.wgsl" { "pass" } else { "fail" }.to_owned()))
        .collect();
    assert_eq!(live, wanted, "the live verdicts (left) after the fix of light.wgsl");
    phase("edits");

    // Check judges the lab's tasks as the native grader does on their public views: here with
    // one known mistake in Task 2.3 (shadow.wgsl), which fails, and every other task passes.
    // Picking the task opens its file.
    let compiles = number(&status, "compiles");
    click_centre(&mut browser, rect(&status, "tasks", "shadow-2.3"));
    let status = wait_for(&mut browser, "shadow.wgsl open", |s| s["open_file"][0] == "shadow.wgsl");
    // Opening the task shows its output, the final image: back to the shadow term.
    let status = shadow_term(&mut browser, &status);
    replace_text(&mut browser, &status, &mistaken[1].1);
    let status = wait_drawn(&mut browser, "the mistake compiled", compiles);
    let checking = Instant::now();
    click_centre(&mut browser, rect_of(&status["check_button"]));
    let checked = page::wait_within(&mut browser, "Check's verdicts", Duration::from_secs(300), |s| {
        s["checking"] == false && s["reports"].as_array().is_some_and(|r| !r.is_empty())
    });
    eprintln!("Check of the shadow lab in the page: {:.1} s", checking.elapsed().as_secs_f64());
    let ((grader, grader_hints), (envmap_grader, envmap_hints), (others_grader, _)) =
        graded.join().expect("the native grades");
    phase("native grades");
    assert!(!grader_hints.is_empty(), "the grader has a hint for the suite's known mistake");
    let page: Vec<(String, String)> = serde_json::from_value(checked["reports"].clone()).expect("verdicts");
    let expected = expected_verdicts(&tasks, "shadow", &["shadow-2.3"]);
    let sorted = |v: &[(String, String)]| {
        let mut v = v.to_vec();
        v.sort();
        v
    };
    assert_eq!(sorted(&page), expected, "the page's verdicts (left) are not Task 2.3 failing and the rest passing");
    assert_eq!(sorted(&grader), expected, "the grader's verdicts (left) are not Task 2.3 failing and the rest passing");
    assert_eq!(page, grader, "the page's verdicts (left) differ from the grader's (right)");
    // The selected task failed: the page looks for its hint among the known mistakes, and
    // finds the grader's.
    let hinted = page::wait_within(&mut browser, "the failing task's hint", Duration::from_secs(120), |s| {
        s["diagnosing"] == false && s["hints"].as_array().is_some_and(|h| !h.is_empty())
    });
    eprintln!("Check and the hint of shadow-2.3 in the page: {:.1} s", checking.elapsed().as_secs_f64());
    let hints: Vec<String> = serde_json::from_value(hinted["hints"].clone()).expect("hint lines");
    assert_eq!(hints, grader_hints, "the page's hint (left) differs from the grader's (right)");
    next_frame(&mut browser);
    save_screenshot(&browser.screenshot(), "web-check.png");
    phase("Check of the shadow lab");

    // The pixel inspector, clicked where the pictures differ, names the mistaken task's value
    // first.
    let shot = browser.screenshot();
    let [yours, theirs] = ["yours", "reference"].map(|p| crop(&shot, rect(&checked, "pictures", p), offset));
    let (x, y) = (0..PICTURE[1])
        .flat_map(|y| (0..PICTURE[0]).map(move |x| (x, y)))
        .find(|&(x, y)| (x % 4, y % 4) == (2, 2) && pixel_distance(yours.get_pixel(x, y), theirs.get_pixel(x, y)) > 200)
        .expect("a pixel where the mistake shows");
    let picture = rect(&checked, "pictures", "yours");
    click(&mut browser, picture[0] + x as f32 + 0.5, picture[1] + y as f32 + 0.5);
    let inspected =
        wait_for(&mut browser, "the inspector's values", |s| s["inspection"].as_str().is_some_and(|t| !t.is_empty()));
    let summary = inspected["inspection"].as_str().unwrap();
    assert!(summary.contains("(shadow-2.3)"), "the inspector at ({x}, {y}) does not name Task 2.3 first: {summary}");
    eprintln!("the inspector at ({x}, {y}): {summary}");
    click_centre(&mut browser, rect_of(&inspected["inspector_close"]));
    wait_for(&mut browser, "the inspector closed", |s| s["inspection"].is_null());

    // The page takes the next edit after a Check: the fix of shadow.wgsl compiles and the
    // picture becomes the reference's.
    let status = wait_for(&mut browser, "shadow.wgsl still open", |s| s["open_file"][0] == "shadow.wgsl");
    let compiles = number(&status, "compiles");
    replace_text(&mut browser, &status, &solution("shadow.wgsl"));
    let fixed = wait_drawn(&mut browser, "the fix compiled and drawn", compiles);
    let yours = crop(&browser.screenshot(), rect(&fixed, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&native, &yours);
    assert!(same, "the fixed picture is not the reference's: {measured}");
    let fixed_difference = difference(&mut browser, &fixed);
    assert!(fixed_difference < 1e-4, "the reference's code differs from the reference: mean FLIP {fixed_difference}");
    phase("inspector and fix");

    // Download gives the submission: every lab's files laid out like shaders/, the open lab's
    // as edited and the others' as handed out.
    let status = wait_for(&mut browser, "side by side", on_screen);
    let labs: Vec<String> = status["labs"].as_array().unwrap().iter().map(|l| l[0].as_str().unwrap().into()).collect();
    let mut submitted: Vec<(String, String)> = labs
        .iter()
        .flat_map(|lab| {
            lab_files(lab).iter().map(move |&file| {
                let text = if lab == "shadow" { solution(file) } else { handout(lab, file) };
                (format!("{lab}/{file}"), text)
            })
        })
        .collect();
    submitted.sort();
    let download_button = rect_of(&status["download_button"]);
    let (name, saved) = input::download(&mut browser, &downloads, |b| click_centre(b, download_button));
    assert_eq!(name, "shadelab-submission.zip");
    let zip = std::fs::read(&saved).expect("the downloaded file");
    let mut entries: Vec<(String, String)> = shadelab_grade::zip::read(&zip)
        .expect("the download is a zip")
        .into_iter()
        .map(|(path, bytes)| (path, String::from_utf8(bytes).expect("UTF-8 text")))
        .collect();
    entries.sort();
    let names = |e: &[(String, String)]| e.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&entries), names(&submitted), "the download's files (left) are not every lab's (right)");
    assert!(entries == submitted, "the downloaded files are not the student's as edited");
    // Uploading it back, after another edit, restores those files: the editor's, the picture,
    // and every lab's kept files.
    let compiles = number(&status, "compiles");
    replace_text(&mut browser, &status, &handout("shadow", "shadow.wgsl"));
    let edited = wait_drawn(&mut browser, "another edit", compiles);
    let zip_file = work.join("shadelab-submission.zip");
    std::fs::copy(&saved, &zip_file).expect("the zip copied under its name");
    let compiles = number(&edited, "compiles");
    let upload_button = rect_of(&edited["upload_button"]);
    input::pick_file(&mut browser, &zip_file, |b| click_centre(b, upload_button));
    let notice = format!("shadelab-submission.zip: {} file(s) taken", entries.len());
    let uploaded = wait_for(&mut browser, "the upload taken", |s| {
        s["notice"] == notice.as_str() && number(s, "compiles") > compiles && on_screen(s)
    });
    assert!(compiled_clean(&uploaded), "the uploaded files do not compile: {uploaded}");
    assert_eq!(
        uploaded["open_file"][1].as_u64(),
        Some(solution("shadow.wgsl").len() as u64),
        "the editor does not hold the uploaded shadow.wgsl (its length in bytes, left): {uploaded}"
    );
    let yours = crop(&browser.screenshot(), rect(&uploaded, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&native, &yours);
    assert!(same, "after the upload the picture is not the uploaded code's: {measured}");
    for (path, text) in &entries {
        let kept = stored(&mut browser, &format!("shadelab/shaders/{path}"));
        assert!(kept.as_deref() == Some(text), "the page does not keep the uploaded {path}");
    }
    phase("download and upload");

    // Code whose first frame never finished (a shader that does not end stalls the browser's
    // GPU, and the device goes) is not drawn again by a reload. From here the GPU never says
    // its work is done, as a stalled one does not: the page notes the changed code before its
    // first frame, and the note stays.
    let drawing = "shadelab/drawing";
    wait_stored(&mut browser, "the note of a finished first frame is removed", drawing, |v| v.is_none());
    browser.evaluate("GPUQueue.prototype.onSubmittedWorkDone = function () { return new Promise(() => {}); }");
    let status = wait_for(&mut browser, "the fix", on_screen);
    let (compiles, draws) = (number(&status, "compiles"), number(&status, "draws"));
    let stalling = format!("{}\n// drawn while the GPU stalls\n", solution("shadow.wgsl"));
    replace_text(&mut browser, &status, &stalling);
    let stalled = wait_for(&mut browser, "the changed code drawn", |s| {
        number(s, "compiles") > compiles && number(s, "draws") > draws && s["drawn_compile"] == s["compiles"]
    });
    let key = stalled["files_key"].as_str().expect("the files' key").to_owned();
    let noted = wait_stored(&mut browser, "the page notes the code on the GPU", drawing, |v| v.is_some());
    assert_eq!(noted.as_deref(), Some(key.as_str()), "the note is not of the code drawn");
    // The device goes as a stalled GPU's does; the page says so outside the canvas, with a
    // Reload button a user can click, and the reload brings the picture back.
    browser.evaluate("window.shadelabDevices.forEach(d => d.destroy())");
    let deadline = Instant::now() + Duration::from_secs(30);
    let notice: Value = loop {
        if let Some(notice) = browser.evaluate(DEVICE_LOST_NOTICE).as_str() {
            break serde_json::from_str(notice).expect("JSON");
        }
        assert!(
            Instant::now() < deadline,
            "the page never said the device was lost; console:\n{}",
            browser.console.join("\n")
        );
        next_frame(&mut browser);
    };
    assert_eq!(notice[1], true, "the Reload button is hidden under something: {notice}");
    assert!(notice[2].as_str().is_some_and(|t| t.contains("lost the graphics device")), "{notice}");
    browser.forget_events("Page.loadEventFired");
    click_centre(&mut browser, rect_of(&notice[0]));
    browser.wait_event("Page.loadEventFired", Duration::from_secs(60), |_| true);
    let abandoned = wait_for(&mut browser, "the stalled code left undrawn", |s| {
        s["state"] == "ready" && number(s, "draws") >= 1 && number(s, "shown") >= number(s, "draws")
    });
    phase("stall, lost device and reload");
    assert_eq!(abandoned["files_key"], key.as_str(), "the edits were not kept over the reload: {abandoned}");
    assert_eq!(abandoned["saved_views"], saved_views, "the saved view was not kept over the reload");
    assert_eq!(abandoned["abandoned"], true, "the stalled code was not noted as such: {abandoned}");
    assert_eq!(number(&abandoned, "compiles"), 0, "the stalled code was compiled again: {abandoned}");
    let shown: Vec<&str> = abandoned["pictures"].as_array().unwrap().iter().map(|p| p[0].as_str().unwrap()).collect();
    assert_eq!(shown, ["reference"], "only the reference is drawn: {abandoned}");
    let status = shadow_term(&mut browser, &abandoned);
    let again = crop(&browser.screenshot(), rect(&status, "pictures", "reference"), offset);
    let (same, measured) = same_picture(&native, &again);
    assert!(same, "after the reload the reference's picture is not back: {measured}");
    // Changing the code draws it again: the kept edits, the reference's code.
    click_centre(&mut browser, rect(&status, "tabs", "shadow.wgsl"));
    let status = wait_for(&mut browser, "shadow.wgsl open", |s| s["open_file"][0] == "shadow.wgsl");
    assert_eq!(status["open_file"][1].as_u64(), Some(stalling.len() as u64), "the kept shadow.wgsl: {status}");
    replace_text(&mut browser, &status, &solution("shadow.wgsl"));
    let redrawn = wait_for(&mut browser, "the changed code drawn", |s| {
        number(s, "compiles") == 1
            && s["abandoned"] == false
            && on_screen(s)
            && s["pictures"].as_array().is_some_and(|p| p.len() == 2)
    });
    let yours = crop(&browser.screenshot(), rect(&redrawn, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&native, &yours);
    assert!(same, "after the reload the student's kept edits do not draw the reference's picture: {measured}");

    // Another lab's Check (the environment lab's cube map, its own views and tolerances) agrees
    // with the grader too: the reference with a known mistake in Task 3.2, and its hint.
    click_centre(&mut browser, rect(&redrawn, "labs", "envmap"));
    let status = wait_for(&mut browser, "the environment lab", |s| s["lab"] == "envmap" && on_screen(s));
    click_centre(&mut browser, rect(&status, "tasks", "envmap-3.2"));
    let status = wait_for(&mut browser, "envmap.wgsl open", |s| s["open_file"][0] == "envmap.wgsl");
    let checked = envmap_check(&mut browser, &status, &envmap_mistaken);
    let page: Vec<(String, String)> = serde_json::from_value(checked["reports"].clone()).expect("verdicts");
    let expected = expected_verdicts(&tasks, "envmap", &["envmap-3.2"]);
    assert_eq!(sorted(&page), expected, "the page's verdicts (left) are not Task 3.2 failing, 3.1 and 3.3 passing");
    assert_eq!(sorted(&envmap_grader), expected, "the grader's verdicts (left) are not those");
    assert_eq!(page, envmap_grader, "the page's verdicts (left) differ from the grader's (right)");
    let hinted = page::wait_within(&mut browser, "Task 3.2's hint", Duration::from_secs(120), |s| {
        s["diagnosing"] == false && s["hints"].as_array().is_some_and(|h| !h.is_empty())
    });
    let hints: Vec<String> = serde_json::from_value(hinted["hints"].clone()).expect("hint lines");
    assert_eq!(hints, envmap_hints, "the page's hint (left) differs from the grader's (right)");
    eprintln!("envmap: {page:?}, {hints:?}");
    // Known mistakes of Tasks 3.1 and 3.3 (Task 3.2 right) fail those two, as the grader says.
    let checked = envmap_check(&mut browser, &hinted, &envmap_others);
    let page: Vec<(String, String)> = serde_json::from_value(checked["reports"].clone()).expect("verdicts");
    let expected = expected_verdicts(&tasks, "envmap", &["envmap-3.1", "envmap-3.3"]);
    assert_eq!(sorted(&page), expected, "the page's verdicts (left) are not Tasks 3.1 and 3.3 failing, 3.2 passing");
    assert_eq!(sorted(&others_grader), expected, "the grader's verdicts (left) are not those");
    assert_eq!(page, others_grader, "the page's verdicts (left) differ from the grader's (right)");
    phase("Checks of the environment lab");

    // How wrong, in the page: the environment lab's pictures against 16 samples a pixel, and
    // 64² faces raise the reference's error.
    let listed =
        |s: &Value, name: &str| s["parameter_controls"].as_array().is_some_and(|c| c.iter().any(|c| c[0] == name));
    // Straight from the Check, the editor as it was, once the window holds still: a status
    // gives the places of the window its frame drew and the state after that frame's news, so
    // the status that first shows the Check done places the header where it was before the
    // report's line above it was drawn.
    let status = settled(&mut browser, "the environment lab at rest", |s| on_screen(s) && s["diagnosing"] == false);
    click_centre(&mut browser, rect(&status, "parameter_controls", "panel"));
    let opened = wait_for(&mut browser, "the parameters", |s| listed(s, "measure"));
    click_centre(&mut browser, rect(&opened, "parameter_controls", "measure"));
    let own = wait_for(&mut browser, "the lab's faces measured", is_measured);
    assert!(rmse(&own).iter().all(|e| e.is_finite() && *e > 0.0), "{}", own["measurement"]);
    click_centre(&mut browser, rect(&own, "parameter_controls", "texture.size=64"));
    let frame = own["measurement"]["frame"].clone();
    let coarse =
        wait_for(&mut browser, "the 64² faces measured", |s| is_measured(s) && s["measurement"]["frame"] != frame);
    assert!(
        rmse(&coarse)[1] > rmse(&own)[1],
        "the reference's RMSE: {:?} at 64², {:?} at the lab's 1024²",
        rmse(&coarse),
        rmse(&own)
    );
    eprintln!("measured in the page: {:?} at 1024², {:?} at 64²", rmse(&own), rmse(&coarse));
    phase("how wrong, in the page");
}

/// The page's status once its live verdicts are in and no check runs: the page idle.
fn live_verdicts_in(browser: &mut Browser) -> serde_json::Value {
    page::wait_within(browser, "the live verdicts", Duration::from_secs(300), |s| {
        s["checking"] == false && s["reports"].as_array().is_some_and(|r| !r.is_empty())
    })
}

/// A browser with neither WebGPU nor WebGL2, and a page whose lab files are not beside it,
/// each say in plain words what is missing, instead of a blank page.
#[test]
fn a_page_that_cannot_start_says_why() {
    let _one = one_at_a_time();
    let root = root();
    let work = Scratch::new("cannot-start");
    let site = work.join("site");
    site::build(&root, &site).unwrap_or_else(|e| panic!("the site was not built: {e}"));
    // The same page, without the bundle beside it.
    let bare = work.join("bare");
    std::fs::create_dir_all(&bare).unwrap();
    for entry in std::fs::read_dir(&site).unwrap().map(Result::unwrap) {
        if entry.file_name() != "bundle" {
            std::fs::copy(entry.path(), bare.join(entry.file_name())).unwrap();
        }
    }

    let mut browser = Browser::start(&work.join("without-graphics"), Graphics::None);
    browser.navigate(&serve::serve(&site));
    let shown = "(() => { const n = document.getElementById('cannot-start'); \
                 return n && !n.hidden ? n.textContent.replace(/\\s+/g, ' ') : null; })()";
    let deadline = Instant::now() + Duration::from_secs(60);
    let notice = loop {
        match browser.evaluate(shown).as_str() {
            Some(text) => break text.to_owned(),
            None if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(200)),
            None => panic!("no notice within 60 s; console:\n{}", browser.console.join("\n")),
        }
    };
    assert!(
        notice.contains("shadelab cannot start in this browser: it gives the page neither WebGPU nor WebGL2"),
        "{notice}"
    );
    drop(browser);

    let mut browser = Browser::start(&work.join("without-bundle"), Graphics::WebGpu);
    browser.navigate(&serve::serve(&bare));
    let status = wait_for(&mut browser, "the lab's failure to start", |s| s["state"] == "failed");
    let failure = status["failure"].as_str().unwrap_or_default();
    assert!(failure.contains("the lab's files could not be fetched") && failure.contains("files.txt"), "{failure}");
}

/// Where the browser has no WebGPU the page runs on WebGL2, as the original lab did: the lab
/// draws the native renderer's picture, Check's verdicts and hint are the native grader's, and
/// the inspector, which WebGL2 cannot run, says so.
#[test]
fn on_webgl2_the_page_draws_and_checks_as_the_grader_does() {
    let _one = one_at_a_time();
    let root = root();
    let work = Scratch::new("webgl2");
    let site = work.join("site");
    let native = std::thread::spawn(native_reference);
    let graded = std::thread::spawn(|| native_verdicts("shadow", &with_mistakes(&["shadow-2.3"]), "shadow-2.3"));
    site::build(&root, &site).unwrap_or_else(|e| panic!("the site was not built: {e}"));
    let mut browser = Browser::start(&work.join("profile"), Graphics::WebGl2);
    browser.navigate(&serve::serve(&site));
    wait_for(&mut browser, "the lab drawn", on_screen);
    let status = live_verdicts_in(&mut browser);
    assert_eq!(status["backend"], "gl", "the page draws with WebGL2");
    let status = shadow_term(&mut browser, &status);
    let native = native.join().expect("the native render");
    let shot = browser.screenshot();
    let offset = alignment(&shot, rect(&status, "pictures", "reference"), &native);
    let reference = crop(&shot, rect(&status, "pictures", "reference"), offset);
    let (same, measured) = same_picture(&native, &reference);
    assert!(same, "the reference's shadow term on WebGL2 is not the native renderer's: {measured}");
    panels_from_copies(&mut browser, &status);

    // The reference's light.wgsl, and shadow.wgsl with a known mistake of Task 2.3: Check fails
    // 2.3 alone, as the native grader does, with its hint.
    let tasks = load_tasks(&root.join("tasks")).expect("the tasks");
    let mistaken = with_mistakes(&["shadow-2.3"]);
    let compiles = number(&status, "compiles");
    replace_text(&mut browser, &status, &mistaken[0].1);
    wait_drawn(&mut browser, "light.wgsl compiled", compiles);
    // A click while the live verdicts build their pipelines, which on WebGL2 blocks the
    // page's thread for seconds at a time, still lands.
    let status = wait_for(&mut browser, "the live verdicts under way", |s| s["checking"] == true);
    click_centre(&mut browser, rect(&status, "tasks", "shadow-2.3"));
    let status = wait_for(&mut browser, "shadow.wgsl open", |s| s["open_file"][0] == "shadow.wgsl");
    let compiles = number(&status, "compiles");
    replace_text(&mut browser, &status, &mistaken[1].1);
    let status = wait_drawn(&mut browser, "the mistake compiled", compiles);
    click_centre(&mut browser, rect_of(&status["check_button"]));
    let hinted = page::wait_within(&mut browser, "Check's verdicts and hint", Duration::from_secs(300), |s| {
        s["checking"] == false
            && s["diagnosing"] == false
            && s["reports"].as_array().is_some_and(|r| !r.is_empty())
            && s["hints"].as_array().is_some_and(|h| !h.is_empty())
    });
    let (grader, grader_hints) = graded.join().expect("the native grades");
    let page: Vec<(String, String)> = serde_json::from_value(hinted["reports"].clone()).expect("verdicts");
    let mut sorted = page.clone();
    sorted.sort();
    assert_eq!(sorted, expected_verdicts(&tasks, "shadow", &["shadow-2.3"]), "the page's verdicts on WebGL2");
    assert_eq!(page, grader, "the page's verdicts on WebGL2 (left) differ from the grader's (right)");
    let hints: Vec<String> = serde_json::from_value(hinted["hints"].clone()).expect("hint lines");
    assert_eq!(hints, grader_hints, "the page's hint on WebGL2 (left) differs from the grader's (right)");

    // The inspector cannot run here, and says why.
    let picture = rect(&hinted, "pictures", "yours");
    click(&mut browser, picture[0] + picture[2] / 2.0, picture[1] + picture[3] / 2.0);
    let inspected =
        wait_for(&mut browser, "the inspector's answer", |s| s["inspection"].as_str().is_some_and(|t| !t.is_empty()));
    let said = inspected["inspection"].as_str().unwrap();
    assert!(said.contains("WebGL2 offers none"), "{said}");
}
