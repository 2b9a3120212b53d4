//! The web build in a real browser: Chromium headless on SwiftShader's WebGPU, driven through
//! the DevTools protocol. The site is built first (`./dev site`), so the page under test is the
//! code under test.

mod cdp;
mod serve;

use cdp::Browser;
use serde_json::Value;
use shadelab_grade::manifest::Output;
use shadelab_grade::metric::flip_pictures;
use shadelab_render::{Gpu, RenderRequest, Renderer, Scene, View};
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

/// The page's time at start and its pictures' size (see the app).
const START_TIME: f64 = 2.0;
const PICTURE: [u32; 2] = [480, 360];

fn root() -> PathBuf {
    shadelab_render::workspace_root()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadelab-browser-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temp folder");
    dir
}

/// The page's status once `ready` holds of it.
fn wait_for(browser: &mut Browser, what: &str, ready: impl Fn(&Value) -> bool) -> Value {
    wait_within(browser, what, Duration::from_secs(60), ready)
}

fn wait_within(browser: &mut Browser, what: &str, within: Duration, ready: impl Fn(&Value) -> bool) -> Value {
    let deadline = Instant::now() + within;
    loop {
        let status = browser.evaluate("window.shadelabStatus || null");
        let status: Value = status.as_str().and_then(|s| serde_json::from_str(s).ok()).unwrap_or(Value::Null);
        if ready(&status) {
            return status;
        }
        if Instant::now() >= deadline {
            let shot = std::env::temp_dir().join("shadelab-browser-failure.png");
            let _ = browser.screenshot().save(&shot);
            eprintln!("the page as it was: {}", shot.display());
        }
        assert!(
            Instant::now() < deadline,
            "the page never showed {what}; last status {status}; console:\n{}",
            browser.console.join("\n")
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

fn rect(status: &Value, list: &str, name: &str) -> [f32; 4] {
    let entry = status[list].as_array().and_then(|l| l.iter().find(|e| e[0] == name));
    let r = entry.unwrap_or_else(|| panic!("the page shows no {name} in {list}: {status}"));
    rect_of(r[1].as_array().expect("a rectangle"))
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

/// The shadow lab's files as the test types them: the reference's, with the first known
/// mistake of `task` (a task of shadow.wgsl) in place of the task's functions.
fn with_mistake(task: &str) -> Vec<(String, String)> {
    use shadelab_grade::manifest::load_tasks;
    use shadelab_grade::mutation::Expect;
    use shadelab_grade::reference::Reference;
    use shadelab_render::shader::NamedText;
    let root = root();
    let reference = Reference::open(&root).expect("the reference");
    let tasks = load_tasks(&root.join("tasks")).expect("the tasks");
    let loaded = tasks.iter().find(|t| t.task.id == task).expect("the task");
    let set = reference.lab(loaded.lab()).expect("the reference loads");
    let mistakes = reference.mutations(task).expect("the mutations");
    let mistake = mistakes.iter().find(|m| matches!(m.expect, Expect::Wrong { .. })).expect("a known mistake");
    let file = [NamedText { name: &loaded.task.file, text: &mistake.text }];
    let spliced = shadelab_grade::check::splice(&set, loaded.lab(), loaded, &file, None).expect("the mistake splices");
    loaded
        .lab()
        .files()
        .iter()
        .map(|&name| (name.to_owned(), spliced.get(name).expect("the lab's file").text.clone()))
        .collect()
}

/// The native grader's verdict on each task of `lab` on its public views for `files` (the lab's),
/// and its hint for `task`.
fn native_verdicts(lab: &str, files: &[(String, String)], task: &str) -> (Vec<(String, String)>, Vec<String>) {
    let root = root();
    let submission = temp_dir("submission");
    std::fs::create_dir_all(submission.join(lab)).unwrap();
    for (name, text) in files {
        std::fs::write(submission.join(lab).join(name), text).unwrap();
    }
    let gpu = Gpu::headless().expect("a GPU adapter (lavapipe)");
    let mut grader = shadelab_grade::Grader::new(&gpu, &root).expect("the grader");
    let only = grader.tasks().iter().filter(|t| t.lab().name() == lab).map(|t| t.task.id.clone()).collect();
    let options = shadelab_grade::GradeOptions { only, skip_hints: false, skip_combined: true, ..Default::default() };
    let report = grader.grade(&shadelab_grade::Submission::open(&submission).unwrap(), &options);
    let _ = std::fs::remove_dir_all(&submission);
    let verdicts = report.tasks.iter().map(|t| (t.id.clone(), t.verdict().as_str().to_owned())).collect();
    let hints = report.tasks.iter().find(|t| t.id == task).map(|t| t.hint_lines()).unwrap_or_default();
    (verdicts, hints)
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

/// Reloads the page and waits for the lab, compiled once from the kept files without errors.
fn reload(browser: &mut Browser) -> Value {
    browser.call("Page.reload", serde_json::json!({}));
    std::thread::sleep(Duration::from_millis(500));
    let reloaded = wait_for(browser, "the lab after a reload", |s| {
        s["state"] == "ready" && number(s, "draws") >= 1 && number(s, "compiles") == 1
    });
    assert!(reloaded["diagnostics"].as_array().is_some_and(Vec::is_empty), "{reloaded}");
    reloaded
}

/// The docs' pictures of the page: `SHADELAB_WEB_SCREENSHOTS=docs/images` writes them there.
fn save_screenshot(shot: &image::RgbaImage, name: &str) {
    if let Some(folder) = std::env::var_os("SHADELAB_WEB_SCREENSHOTS") {
        // Relative to the workspace (tests run in the crate's folder).
        shot.save(root().join(folder).join(name)).expect("the screenshot is written");
    }
}

fn rect_of(r: &[Value]) -> [f32; 4] {
    [0, 1, 2, 3].map(|i| r[i].as_f64().expect("a number") as f32)
}

fn click_centre(browser: &mut Browser, r: [f32; 4]) {
    browser.click(r[0] + r[2] / 2.0, r[1] + r[3] / 2.0);
}

/// Replaces the open file's whole text with `text`, as a student pasting it would, and waits
/// until the editor holds it.
fn replace_text(browser: &mut Browser, status: &Value, text: &str) {
    let editor =
        status["editor"].as_array().expect("an editor").iter().map(|v| v.as_f64().unwrap() as f32).collect::<Vec<_>>();
    browser.click(editor[0] + 60.0, editor[1] + 10.0);
    std::thread::sleep(Duration::from_millis(100));
    browser.press("a", "KeyA", 65, 2);
    browser.paste(text);
    wait_for(browser, "the pasted text in the editor", |s| s["open_file"][1] == text.len());
}

fn number(status: &Value, key: &str) -> u64 {
    status[key].as_u64().unwrap_or(0)
}

#[test]
fn the_page_draws_the_lab_marks_errors_at_their_line_checks_as_the_grader_does_and_keeps_edits() {
    let root = root();
    let work = temp_dir("site");
    let site = work.join("site");
    let built = Command::new("bash").arg(root.join("dev")).arg("site").arg(&site).status().expect("bash runs");
    assert!(built.success(), "./dev site failed");
    // What the native grader says of the shadow lab with one known mistake, for the page's
    // Check to agree with.
    let mistaken = with_mistake("shadow-2.3");
    let (grader, grader_hints) = native_verdicts("shadow", &mistaken, "shadow-2.3");
    let envmap_mistaken = with_mistake("envmap-3.2");
    let (envmap_grader, envmap_hints) = native_verdicts("envmap", &envmap_mistaken, "envmap-3.2");
    assert!(!grader_hints.is_empty(), "the grader has a hint for the suite's known mistake");
    let base = serve::serve(&site);
    let mut browser = Browser::start(&work.join("profile"));
    browser.navigate(&base);

    // The reference draws the lab's picture.
    let status = wait_for(&mut browser, "the lab drawn", |s| s["state"] == "ready" && number(s, "draws") >= 1);
    assert_eq!(status["lab"], "shadow", "the page opens on the shadow lab");
    let draws = number(&status, "draws");
    click_centre(&mut browser, rect(&status, "views", View::ShadowTerm.label()));
    let status = wait_for(&mut browser, "the shadow term", |s| number(s, "draws") > draws);
    let native = native_reference();
    let shot = browser.screenshot();
    let offset = alignment(&shot, rect(&status, "pictures", "reference"), &native);
    let reference = crop(&shot, rect(&status, "pictures", "reference"), offset);
    let handout = crop(&shot, rect(&status, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&native, &reference);
    assert!(same, "the page's reference is not the lab's picture: {measured}");
    let (same, measured) = same_picture(&native, &handout);
    assert!(!same, "the handout's picture should differ from the reference's: {measured}");
    let handout_difference = difference(&mut browser, &status);
    assert!(handout_difference > 0.01, "the difference view shows no difference: mean FLIP {handout_difference}");

    // A broken edit is marked at its line, and the last good shader keeps drawing.
    let light = std::fs::read_to_string(root.join("shaders/shadow/light.wgsl")).unwrap();
    let broken = format!("{light}\nfn broken() -> f32 {{ return undefined_name; }}\n");
    let broken_line = broken.lines().position(|l| l.starts_with("fn broken")).unwrap() as u64 + 1;
    let compiles = number(&status, "compiles");
    click_centre(&mut browser, rect(&status, "tabs", "light.wgsl"));
    replace_text(&mut browser, &status, &broken);
    let status = wait_for(&mut browser, "the error", |s| number(s, "compiles") > compiles);
    let diagnostics = status["diagnostics"].as_array().cloned().unwrap_or_default();
    assert!(!diagnostics.is_empty(), "the broken edit compiled: {status}");
    assert!(diagnostics[0]["path"].as_str().unwrap().ends_with("light.wgsl"), "{status}");
    assert_eq!(diagnostics[0]["line"].as_u64(), Some(broken_line), "{status}");
    assert!(diagnostics[0]["message"].as_str().unwrap().contains("undefined_name"), "{status}");
    std::thread::sleep(Duration::from_millis(300));
    let shot = browser.screenshot();
    save_screenshot(&shot, "web-error.png");
    let still = crop(&shot, rect(&status, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&handout, &still);
    assert!(same, "the last good shader stopped drawing: {measured}");

    // The fix of light.wgsl (the reference's code, typed in) compiles.
    let solution = |file: &str| std::fs::read_to_string(root.join("solutions/shadow").join(file)).unwrap();
    replace_text(&mut browser, &status, &solution("light.wgsl"));
    let status = wait_for(&mut browser, "the fix of light.wgsl compiled", |s| {
        number(s, "compiles") > compiles + 1 && s["diagnostics"].as_array().is_some_and(Vec::is_empty)
    });

    // Check judges the lab's tasks as the native grader does on their public views: here with
    // one known mistake in Task 2.3 (shadow.wgsl).
    // Picking the task opens its file.
    let compiles = number(&status, "compiles");
    click_centre(&mut browser, rect(&status, "tasks", "shadow-2.3"));
    let status = wait_for(&mut browser, "shadow.wgsl open", |s| s["open_file"][0] == "shadow.wgsl");
    replace_text(&mut browser, &status, &mistaken[1].1);
    let status = wait_for(&mut browser, "the mistake compiled", |s| {
        number(s, "compiles") > compiles && s["diagnostics"].as_array().is_some_and(Vec::is_empty)
    });
    let started = Instant::now();
    click_centre(&mut browser, status["check_button"].as_array().map(|r| rect_of(r)).expect("a Check button"));
    let checked = wait_within(&mut browser, "Check's verdicts", Duration::from_secs(300), |s| {
        s["checking"] == false && s["reports"].as_array().is_some_and(|r| !r.is_empty())
    });
    eprintln!("Check of the shadow lab in the page: {:.1} s", started.elapsed().as_secs_f64());
    let page: Vec<(String, String)> = serde_json::from_value(checked["reports"].clone()).expect("verdicts");
    assert_eq!(page, grader, "the page's verdicts (left) differ from the grader's (right)");
    assert!(page.iter().any(|(id, v)| id == "shadow-2.3" && v == "fail"), "{page:?}");
    assert!(page.iter().filter(|(_, v)| v == "pass").count() >= 5, "{page:?}");
    // The selected task failed: the page looks for its hint among the known mistakes, and
    // finds the grader's.
    let hinted = wait_within(&mut browser, "the failing task's hint", Duration::from_secs(120), |s| {
        s["diagnosing"] == false && s["hints"].as_array().is_some_and(|h| !h.is_empty())
    });
    eprintln!("Check and the hint of shadow-2.3 in the page: {:.1} s", started.elapsed().as_secs_f64());
    let hints: Vec<String> = serde_json::from_value(hinted["hints"].clone()).expect("hint lines");
    assert_eq!(hints, grader_hints, "the page's hint (left) differs from the grader's (right)");
    std::thread::sleep(Duration::from_millis(300));
    save_screenshot(&browser.screenshot(), "web-check.png");

    // The pixel inspector, clicked where the pictures differ, names the mistaken task's value
    // first.
    let shot = browser.screenshot();
    let [yours, theirs] = ["yours", "reference"].map(|p| crop(&shot, rect(&checked, "pictures", p), offset));
    let differs = |x: u32, y: u32| {
        let (a, b) = (yours.get_pixel(x, y), theirs.get_pixel(x, y));
        (0..3).map(|c| u32::from(a[c].abs_diff(b[c]))).sum::<u32>() > 200
    };
    let (x, y) = (0..PICTURE[1])
        .flat_map(|y| (0..PICTURE[0]).map(move |x| (x, y)))
        .find(|&(x, y)| (x % 4, y % 4) == (2, 2) && differs(x, y))
        .expect("a pixel where the mistake shows");
    let picture = rect(&checked, "pictures", "yours");
    browser.click(picture[0] + x as f32 + 0.5, picture[1] + y as f32 + 0.5);
    let inspected =
        wait_for(&mut browser, "the inspector's values", |s| s["inspection"].as_str().is_some_and(|t| !t.is_empty()));
    let summary = inspected["inspection"].as_str().unwrap();
    assert!(summary.contains("(shadow-2.3)"), "the inspector at ({x}, {y}) does not name Task 2.3 first: {summary}");
    eprintln!("the inspector at ({x}, {y}): {summary}");
    click_centre(&mut browser, inspected["inspector_close"].as_array().map(|r| rect_of(r)).expect("a close button"));
    wait_for(&mut browser, "the inspector closed", |s| s["inspection"].is_null());

    // The page takes the next edit after a Check: the fix of shadow.wgsl compiles and the
    // picture becomes the reference's.
    let status = wait_for(&mut browser, "shadow.wgsl still open", |s| s["open_file"][0] == "shadow.wgsl");
    let compiles = number(&status, "compiles");
    replace_text(&mut browser, &status, &solution("shadow.wgsl"));
    let fixed = wait_for(&mut browser, "the fix compiled and drawn", |s| {
        number(s, "compiles") > compiles && s["diagnostics"].as_array().is_some_and(Vec::is_empty)
    });
    std::thread::sleep(Duration::from_millis(500));
    let yours = crop(&browser.screenshot(), rect(&fixed, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&native, &yours);
    assert!(same, "the fixed picture is not the reference's: {measured}");
    let fixed_difference = difference(&mut browser, &fixed);
    assert!(fixed_difference < 1e-4, "the reference's code differs from the reference: mean FLIP {fixed_difference}");

    // The edits are kept over a reload.
    let reloaded = reload(&mut browser);
    let draws = number(&reloaded, "draws");
    click_centre(&mut browser, rect(&reloaded, "views", View::ShadowTerm.label()));
    let reloaded = wait_for(&mut browser, "the shadow term after a reload", |s| number(s, "draws") > draws);
    let yours = crop(&browser.screenshot(), rect(&reloaded, "pictures", "yours"), offset);
    let (same, measured) = same_picture(&native, &yours);
    assert!(same, "after a reload the student's edit is gone: {measured}");

    // Code whose first frame never finished (a shader that does not end stalls the browser's
    // GPU, and the tab or the device goes) is not drawn again by a reload. The page notes the
    // code while its first frame is on the GPU; the note is left here as such a page leaves it.
    let key = serde_json::to_string(reloaded["files_key"].as_str().expect("the files' key")).unwrap();
    browser.evaluate(&format!("localStorage.setItem('shadelab/drawing', {key})"));
    browser.call("Page.reload", serde_json::json!({}));
    std::thread::sleep(Duration::from_millis(500));
    let abandoned = wait_for(&mut browser, "the stalled code left undrawn", |s| {
        s["state"] == "ready" && number(s, "draws") >= 1 && s["abandoned"] == true
    });
    assert_eq!(number(&abandoned, "compiles"), 0, "the stalled code was compiled again: {abandoned}");
    let shown: Vec<&str> = abandoned["pictures"].as_array().unwrap().iter().map(|p| p[0].as_str().unwrap()).collect();
    assert_eq!(shown, ["reference"], "only the reference is drawn: {abandoned}");
    // Changing the code draws it again.
    let status = wait_for(&mut browser, "the editor", |s| s["editor"].is_array());
    let text = format!("{}\n", solution(status["open_file"][0].as_str().unwrap()));
    replace_text(&mut browser, &status, &text);
    wait_for(&mut browser, "the changed code drawn", |s| {
        number(s, "compiles") == 1 && s["abandoned"] == false && s["pictures"].as_array().is_some_and(|p| p.len() == 2)
    });

    // Another lab's Check (the environment lab's cube map, its own views and tolerances) agrees
    // with the grader too: the reference with a known mistake in Task 3.2, and its hint.
    click_centre(&mut browser, rect(&status, "labs", "envmap"));
    let status = wait_for(&mut browser, "the environment lab", |s| {
        s["lab"] == "envmap" && s["state"] == "ready" && number(s, "draws") >= 1
    });
    click_centre(&mut browser, rect(&status, "tasks", "envmap-3.2"));
    let status = wait_for(&mut browser, "envmap.wgsl open", |s| s["open_file"][0] == "envmap.wgsl");
    let compiles = number(&status, "compiles");
    replace_text(&mut browser, &status, &envmap_mistaken[0].1);
    let status = wait_for(&mut browser, "the mistake compiled", |s| {
        number(s, "compiles") > compiles && s["diagnostics"].as_array().is_some_and(Vec::is_empty)
    });
    click_centre(&mut browser, status["check_button"].as_array().map(|r| rect_of(r)).expect("a Check button"));
    let checked = wait_within(&mut browser, "the environment lab's verdicts", Duration::from_secs(300), |s| {
        s["checking"] == false && s["reports"].as_array().is_some_and(|r| !r.is_empty())
    });
    let page: Vec<(String, String)> = serde_json::from_value(checked["reports"].clone()).expect("verdicts");
    assert_eq!(page, envmap_grader, "the page's verdicts (left) differ from the grader's (right)");
    assert!(page.iter().any(|(id, v)| id == "envmap-3.2" && v == "fail"), "{page:?}");
    let hinted = wait_within(&mut browser, "Task 3.2's hint", Duration::from_secs(120), |s| {
        s["diagnosing"] == false && s["hints"].as_array().is_some_and(|h| !h.is_empty())
    });
    let hints: Vec<String> = serde_json::from_value(hinted["hints"].clone()).expect("hint lines");
    assert_eq!(hints, envmap_hints, "the page's hint (left) differs from the grader's (right)");
    eprintln!("envmap: {page:?}, {hints:?}");
    let _ = std::fs::remove_dir_all(&work);
}
