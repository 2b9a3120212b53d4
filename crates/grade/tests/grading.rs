//! The grader as instructors run it: verdicts on the reference and the handout, isolation
//! between tasks, hostile submissions, reports and images.

mod common;

use shadelab_grade::{GradeOptions, Grader, Keep, Submission};
use shadelab_render::{Gpu, Lab, wgpu, workspace_root};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)"))
}

/// A fresh folder of the calling test's own (see [`common::scratch`]).
fn scratch(name: &str) -> tempfile::TempDir {
    common::scratch(&format!("grading-{name}"))
}

fn copy_solutions(to: &Path) {
    for lab in Lab::ALL {
        for file in lab.files() {
            let from = workspace_root().join("solutions").join(lab.name()).join(file);
            std::fs::create_dir_all(to.join(lab.name())).unwrap();
            std::fs::copy(from, to.join(lab.name()).join(file)).unwrap();
        }
    }
}

fn grade_cli(args: &[&str]) -> (Option<i32>, String, serde_json::Value) {
    let folder = scratch("json");
    let json = folder.path().join("report.json");
    let output =
        Command::new(env!("CARGO_BIN_EXE_shadelab-grade")).args(args).arg("--json").arg(&json).output().unwrap();
    let report = std::fs::read_to_string(&json).map(|t| serde_json::from_str(&t).unwrap()).unwrap_or_default();
    (output.status.code(), String::from_utf8_lossy(&output.stdout).into_owned(), report)
}

#[test]
fn the_reference_passes_every_task() {
    let root = workspace_root();
    let (code, stdout, report) = grade_cli(&[root.join("solutions").to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stdout}");
    let tasks = report["tasks"].as_array().unwrap();
    assert_eq!(tasks.len(), task_count());
    for t in tasks {
        assert_eq!(t["passed"], true, "{}", t["id"]);
        assert_eq!(t["score"], 1.0);
        for v in t["views"].as_array().unwrap() {
            assert!(v["student_ms"].as_f64().unwrap() > 0.0 && v["reference_ms"].as_f64().unwrap() > 0.0);
            assert_eq!(v["mean_error"], 0.0);
        }
    }
}

#[test]
fn the_untouched_handout_compiles_and_fails_every_task_with_a_reason() {
    let root = workspace_root();
    let (code, stdout, report) = grade_cli(&[root.join("shaders").to_str().unwrap()]);
    assert_eq!(code, Some(1), "{stdout}");
    for t in report["tasks"].as_array().unwrap() {
        let id = t["id"].as_str().unwrap();
        assert_eq!(t["passed"], false, "{id}");
        assert!(t["error"].is_null() && t["diagnostics"].as_array().unwrap().is_empty(), "{id}: the handout compiles");
        let failing: Vec<_> = t["views"].as_array().unwrap().iter().filter(|v| v["passed"] == false).collect();
        assert!(
            !failing.is_empty() && failing.iter().all(|v| v["feedback"].is_string()),
            "{id}: every failing view says where"
        );
        assert!(t["diagnosis"].is_object(), "{id}: the handout's pictures say something (it is a known mistake)");
    }
    assert!(stdout.contains(&format!("0 of {} tasks passed", task_count())));
}

/// A wrong Task 1.1 fails Task 1.1 only; the combined render shows its effect elsewhere.
#[test]
fn a_wrong_task_fails_only_itself() {
    let dir_folder = scratch("isolation");
    let dir = dir_folder.path().to_owned();
    copy_solutions(&dir);
    let light = dir.join("shadow/light.wgsl");
    let text = std::fs::read_to_string(&light).unwrap().replacen(
        "let true_up = cross(right, forward);",
        "let true_up = -cross(right, forward);",
        1,
    );
    std::fs::write(&light, text).unwrap();

    let mut grader = Grader::new(gpu(), &workspace_root()).unwrap();
    let only: Vec<String> = ["shadow-1.1", "shadow-2.1", "shadow-2.4"].map(String::from).to_vec();
    let report = grader.grade(
        &Submission::open(&dir).unwrap(),
        &GradeOptions { hidden: true, only, out: None, skip_hints: false, skip_combined: false },
    );
    let task = |id: &str| report.tasks.iter().find(|t| t.id == id).unwrap();
    assert!(!task("shadow-1.1").passed);
    assert!(
        task("shadow-2.1").passed && task("shadow-2.4").passed,
        "isolation: other tasks use the reference's light view"
    );
    // A flipped light view is consistent in both passes, so the combined pictures still match:
    // Task 1.1 is judged on the depth map alone, as it should be.
    assert!(task("shadow-2.1").views.iter().all(|v| v.combined.as_ref().is_some_and(|c| c.passed)));
}

#[test]
fn hostile_submissions_get_per_file_errors_and_nothing_outside_is_read() {
    let dir_folder = scratch("hostile");
    let dir = dir_folder.path().to_owned();
    std::fs::create_dir_all(dir.join("shadow")).unwrap();
    std::fs::create_dir_all(dir.join("elsewhere")).unwrap();
    std::os::unix::fs::symlink("/etc/passwd", dir.join("shadow/light.wgsl")).unwrap();
    std::fs::create_dir_all(dir.join("shadow/shadow.wgsl")).unwrap(); // a folder named like the file
    std::os::unix::fs::symlink(dir.join("elsewhere"), dir.join("envmap")).unwrap(); // a linked lab folder
    let submission = Submission::open(&dir).unwrap();

    let light = submission.file(shadow_lab(), "light.wgsl").unwrap_err();
    assert!(light.message.contains("symbolic link"), "{light}");
    let main = submission.file(shadow_lab(), "shadow.wgsl").unwrap_err();
    assert!(main.message.contains("not a regular file"), "{main}");
    let env = submission.file(Lab::from_name("envmap").unwrap(), "envmap.wgsl").unwrap_err();
    assert!(env.message.contains("symbolic link"), "{env}");
    assert!(submission.file(shadow_lab(), "../../etc/passwd").unwrap_err().message.contains("plain relative path"));

    // Oversized, binary, missing.
    let big_folder = scratch("big");
    let big = big_folder.path().to_owned();
    copy_solutions(&big);
    let huge = "// padding\n".repeat(5_000_000);
    std::fs::write(big.join("shadow/shadow.wgsl"), huge).unwrap();
    std::fs::write(big.join("envmap/envmap.wgsl"), [0xff, 0x00, 0xfe, 0x12]).unwrap();
    std::fs::remove_file(big.join("shadow/light.wgsl")).unwrap();
    std::fs::remove_dir_all(big.join("normalmap")).unwrap();
    let s = Submission::open(&big).unwrap();
    assert!(s.file(Lab::from_name("normalmap").unwrap(), "normalmap.wgsl").unwrap_err().message.contains("missing"));
    assert!(s.file(shadow_lab(), "shadow.wgsl").unwrap_err().message.contains("the limit is"));
    assert!(s.file(Lab::from_name("envmap").unwrap(), "envmap.wgsl").unwrap_err().message.contains("UTF-8"));
    assert!(s.file(shadow_lab(), "light.wgsl").unwrap_err().message.contains("missing"));

    // Grading them reports every task as an error and carries on.
    let mut grader = Grader::new(gpu(), &workspace_root()).unwrap();
    let empty = scratch("empty");
    for submission in [&submission, &s, &Submission::open(empty.path()).unwrap()] {
        let report = grader.grade(submission, &GradeOptions::default());
        assert_eq!(report.tasks.len(), task_count());
        assert!(report.tasks.iter().all(|t| !t.passed && t.error.is_some() && !t.diagnostics.is_empty()));
    }
}

#[test]
fn extra_files_are_ignored() {
    let dir_folder = scratch("extra");
    let dir = dir_folder.path().to_owned();
    copy_solutions(&dir);
    std::fs::write(dir.join("shadow/notes.txt"), "my notes").unwrap();
    std::fs::write(dir.join("shadow/extra.wgsl"), [0xff; 64]).unwrap();
    std::fs::create_dir_all(dir.join("shadow/backup/old")).unwrap();
    std::os::unix::fs::symlink("/etc", dir.join("shadow/etc")).unwrap();
    let mut grader = Grader::new(gpu(), &workspace_root()).unwrap();
    let options = GradeOptions {
        hidden: false,
        only: vec!["shadow-2.5".into()],
        out: None,
        skip_hints: true,
        skip_combined: true,
    };
    let report = grader.grade(&Submission::open(&dir).unwrap(), &options);
    assert!(report.all_passed(), "{}", report.table());
}

#[test]
fn a_lost_device_fails_the_task_it_happened_in_and_grading_carries_on() {
    // A device of its own: this test destroys it.
    let gpu = Gpu::headless().unwrap();
    let mut grader = Grader::new(&gpu, &workspace_root()).unwrap();
    let options = GradeOptions {
        hidden: false,
        only: vec!["shadow-2.5".into(), "envmap-3.3".into()],
        out: None,
        skip_hints: true,
        skip_combined: true,
    };
    let first_folder = scratch("lost-first");
    let first = first_folder.path().to_owned();
    copy_solutions(&first);
    assert!(grader.grade(&Submission::open(&first).unwrap(), &options).all_passed());

    // Another submission whose task functions read differently (so no render of them is
    // kept), graded after the loss.
    let second_folder = scratch("lost-second");
    let second = second_folder.path().to_owned();
    copy_solutions(&second);
    for (file, function) in [("shadow/shadow.wgsl", "fn shade("), ("envmap/envmap.wgsl", "fn environment_colour(")] {
        let text = std::fs::read_to_string(second.join(file)).unwrap();
        let at = text.find(function).unwrap();
        let body = at + text[at..].find('{').unwrap() + 1;
        std::fs::write(second.join(file), format!("{}\n    // a student's copy{}", &text[..body], &text[body..]))
            .unwrap();
    }
    gpu.device.destroy();
    let report = grader.grade(&Submission::open(&second).unwrap(), &options);
    let (lost, next) = (&report.tasks[0], &report.tasks[1]);
    assert!(!lost.passed && lost.error.as_deref().is_some_and(|e| e.contains("device was lost")), "{lost:?}");
    assert!(next.passed, "the next task runs on a new device: {next:?}");
}

/// Every file and folder under `dir`: a file with its size and modification time, a folder
/// with none (a folder's time changes when a temporary file comes and goes in it).
fn tree(dir: &Path) -> std::collections::BTreeMap<PathBuf, (u64, std::time::SystemTime)> {
    let mut files = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let meta = std::fs::symlink_metadata(entry.path()).unwrap();
            if meta.is_dir() {
                files.insert(entry.path(), (0, std::time::UNIX_EPOCH));
                stack.push(entry.path());
            } else {
                files.insert(entry.path(), (meta.len(), meta.modified().unwrap()));
            }
        }
    }
    files
}

/// Images and reports go under `--out` and nowhere else, whatever the manifests and the class
/// folders are called: task ids and view names with `..`, absolute paths and unicode, student
/// folders with unicode and leading dashes. Everything is under one fresh folder (the checkout,
/// the class, the temporary folder, the working directory and `--out`, nested deep enough that
/// the names' `../../..` from any folder the grader writes in lands inside it), which is the
/// same file for file afterwards outside `--out`; the absolute name's folder, the real
/// temporary one, gets nothing of that name.
#[test]
fn nothing_outside_out_is_written_whatever_the_names() {
    let base_folder = scratch("confined");
    let base = base_folder.path().to_owned();
    // Three levels between the base and every folder the grader is pointed at.
    let deep = base.join("one/two/three");
    let root = deep.join("checkout");
    for folder in ["tasks", "solutions", "assets", "shaders"] {
        common::copy_dir(&workspace_root().join(folder), &root.join(folder));
    }
    let manifest = root.join("tasks/shadow-2.5.json");
    let mut task: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    task["id"] = "../../escape/2.5".into();
    task["title"] = "/etc/passwd".into();
    let absolute = Path::new("/tmp/absolute view");
    let names = ["../../../outside", absolute.to_str().unwrap(), "Ωμέγα ✓ view/..", ".."];
    for (view, name) in task["views"]["public"].as_array_mut().unwrap().iter_mut().zip(names) {
        view["name"] = name.into();
    }
    std::fs::write(&manifest, serde_json::to_string_pretty(&task).unwrap()).unwrap();
    let class = deep.join("class");
    for student in ["café ☕", "-rf", "..dots", "a/../b"] {
        let folder = class.join(student.replace('/', "∕"));
        common::copy_dir(&workspace_root().join("shaders"), &folder);
    }
    let submission = class.join("café ☕");
    let (tmp, cwd) = (deep.join("tmp"), deep.join("cwd"));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::create_dir_all(&cwd).unwrap();
    // Whatever the real temporary folder holds named like the absolute view, before and after.
    let named_like_absolute = || -> Vec<PathBuf> {
        let parent = absolute.parent().unwrap();
        let stem = absolute.file_name().unwrap().to_string_lossy().into_owned();
        let mut found: Vec<PathBuf> = std::fs::read_dir(parent)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().starts_with(&stem))
            .map(|e| e.path())
            .collect();
        found.sort();
        found
    };
    let absolute_before = named_like_absolute();

    let out = deep.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let outside_out = || {
        let mut files = tree(&base);
        files.retain(|path, _| !path.starts_with(&out));
        files
    };
    let before = outside_out();
    assert!(before.len() > 100, "the snapshot holds the checkout and the class: {} files", before.len());
    let run = |args: &[&str]| {
        let status = Command::new(env!("CARGO_BIN_EXE_shadelab-grade"))
            .args(args)
            .args(["--root", root.to_str().unwrap(), "--tasks", "../../escape/2.5,envmap-3.3", "--public"])
            .env("TMPDIR", &tmp)
            .current_dir(&cwd)
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(1), "{args:?}");
    };
    run(&[
        submission.to_str().unwrap(),
        "--out",
        out.join("one").to_str().unwrap(),
        "--json",
        out.join("one.json").to_str().unwrap(),
    ]);
    run(&["--batch", class.to_str().unwrap(), "--out", out.join("class").to_str().unwrap(), "--jobs", "2"]);

    let after = outside_out();
    let changed: Vec<_> = after
        .iter()
        .filter(|(path, meta)| before.get(*path) != Some(meta))
        .map(|(path, _)| path.display().to_string())
        .chain(before.keys().filter(|path| !after.contains_key(*path)).map(|p| format!("{} (removed)", p.display())))
        .collect();
    assert!(changed.is_empty(), "written outside --out: {changed:#?}");
    assert_eq!(named_like_absolute(), absolute_before, "written at the absolute view name");
    let out_canonical = out.canonicalize().unwrap();
    let written = tree(&out);
    assert!(written.values().filter(|(size, _)| *size > 0).count() > 20, "{} files", written.len());
    for path in written.keys() {
        let relative = path.strip_prefix(&out).unwrap();
        assert!(relative.components().all(|c| matches!(c, std::path::Component::Normal(_))), "{}", path.display());
        assert!(path.canonicalize().unwrap().starts_with(&out_canonical), "{}", path.display());
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("one.json")).unwrap()).unwrap();
    for view in report["tasks"].as_array().unwrap().iter().flat_map(|t| t["views"].as_array().unwrap()) {
        assert_eq!(view["hidden"], false);
        for path in view["images"].as_array().unwrap() {
            let image = image::open(path.as_str().unwrap()).unwrap();
            assert_eq!((image.width(), image.height()), (256, 192));
        }
    }
    assert_eq!(shadelab_grade::grader::slug("../../etc/Cron D"), "etc-cron-d");
}

#[test]
fn usage_errors_exit_2() {
    let (code, ..) = grade_cli(&["/no/such/folder"]);
    assert_eq!(code, Some(2));
    let root = workspace_root();
    let (code, ..) = grade_cli(&[root.join("solutions").to_str().unwrap(), "--tasks", "no-such-task"]);
    assert_eq!(code, Some(2));
}

/// What a student reads about the verdict is what the verdict follows from: the tolerances and
/// accepted ranges of the manifest, under every task's instructions.
#[test]
fn every_task_states_how_it_is_judged() {
    let grader = Grader::new(gpu(), &workspace_root()).unwrap();
    for task in grader.tasks() {
        let text = task.judging();
        for view in task.task.views.public.iter().chain(&task.task.views.hidden) {
            for output in task.outputs_of(view) {
                let tolerance = task.task.tolerance(*output);
                assert!(text.contains(&format!("**{}**", output.name())), "{}: {text}", task.task.id);
                assert!(text.contains(&output.unit().show(tolerance.pixel)), "{}: {text}", task.task.id);
            }
        }
    }
    let bias = grader.tasks().iter().find(|t| t.task.id == "shadow-2.4").unwrap().judging();
    assert!(bias.contains("`shadow.bias` may be any value from 0.0005 to 0.003 (the scene's is 0.001)"), "{bias}");
    let lookup = grader.tasks().iter().find(|t| t.task.id == "envmap-3.3").unwrap().judging();
    assert!(lookup.contains("mipmapping on (M)") && lookup.contains("16x anisotropic"), "{lookup}");
    // A view that switches PCF on where the task has it off says so; the PCF task's own
    // views, all with it on, say nothing of it.
    let judging = |id: &str| grader.tasks().iter().find(|t| t.task.id == id).unwrap().judging();
    assert!(judging("shadow-2.5").contains("Some views have soft shadows (PCF) on."), "{}", judging("shadow-2.5"));
    assert!(!judging("shadow-pcf").contains("soft shadows"), "{}", judging("shadow-pcf"));
}

/// The reference rendered on another backend than the submission, a render cache shared by
/// graders on two adapters (each keys its own renders), and the GL compiler refusing
/// `textureSampleLevel` on a `texture_depth_2d` that Vulkan renders.
#[test]
fn backends_grade_alike_and_keep_their_own_cache_entries() {
    let root = workspace_root();
    let (code, stdout, report) = grade_cli(&[
        root.join("solutions").to_str().unwrap(),
        "--tasks",
        "shadow-2.4,envmap-3.3",
        "--reference-backend",
        "gl",
    ]);
    assert_eq!(code, Some(0), "{stdout}");
    let adapter = report["adapter"].as_str().unwrap();
    assert!(adapter.contains("reference on") && adapter.contains("Gl"), "{adapter}");

    let vulkan = Gpu::on(wgpu::Backends::VULKAN).expect("a Vulkan adapter");
    let gl = Gpu::on(wgpu::Backends::GL).expect("a GL adapter (apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)");
    let cache_folder = scratch("shared-cache");
    let cache = cache_folder.path().to_owned();
    let count = || std::fs::read_dir(&cache).map_or(0, |d| d.count());
    let options = GradeOptions {
        hidden: true,
        only: vec!["shadow-2.4".into()],
        out: None,
        skip_hints: true,
        skip_combined: true,
    };
    let solutions = Submission::open(&root.join("solutions")).unwrap();
    let mut on_vulkan = Grader::new(&vulkan, &root).unwrap().with_cache_dir(cache.clone());
    assert!(on_vulkan.grade(&solutions, &options).all_passed());
    let after_vulkan = count();
    assert!(after_vulkan > 0);
    let mut on_gl = Grader::new(&gl, &root).unwrap().with_cache_dir(cache.clone());
    assert!(on_gl.grade(&solutions, &options).all_passed());
    assert_eq!(count(), 2 * after_vulkan, "the GL grader made and kept its own reference renders");

    let dir_folder = scratch("depth-sample-level");
    let dir = dir_folder.path().to_owned();
    copy_solutions(&dir);
    let file = dir.join("shadow/shadow.wgsl");
    let text = std::fs::read_to_string(&file).unwrap().replace(
        "let stored = textureSampleLevel(shadow_map, shadow_sampler, coords.xy, 0.0).r;",
        "let stored = textureSampleLevel(shadow_map_depth, shadow_sampler, coords.xy, 0);",
    );
    std::fs::write(&file, text).unwrap();
    let submission = Submission::open(&dir).unwrap();
    let options = GradeOptions {
        hidden: false,
        only: vec!["shadow-2.4".into()],
        out: None,
        skip_hints: true,
        skip_combined: true,
    };
    let vulkan_report = on_vulkan.grade(&submission, &options);
    assert!(vulkan_report.all_passed(), "{}", vulkan_report.table());
    let gl_report = on_gl.grade(&submission, &options);
    let task = &gl_report.tasks[0];
    assert!(!task.passed && task.error.is_some(), "{}", gl_report.table());
    println!("GL: {:?} {:?}", task.error, task.diagnostics);
}

/// The size limit holds at its edge: a file of exactly 256 KiB is read, one byte more is not.
#[test]
fn the_file_size_limit_is_exact() {
    use shadelab_grade::submission::MAX_FILE_BYTES;
    let dir_folder = scratch("size-limit");
    let dir = dir_folder.path().to_owned();
    copy_solutions(&dir);
    let file = dir.join("shadow/light.wgsl");
    let text = std::fs::read_to_string(&file).unwrap();
    let padded = |extra: u64| {
        let mut t = text.clone();
        t.push_str(&"/".repeat((MAX_FILE_BYTES - text.len() as u64 + extra) as usize));
        t
    };
    std::fs::write(&file, padded(0)).unwrap();
    let s = Submission::open(&dir).unwrap();
    assert_eq!(s.file(shadow_lab(), "light.wgsl").unwrap().text.len() as u64, MAX_FILE_BYTES);
    std::fs::write(&file, padded(1)).unwrap();
    let err = s.file(shadow_lab(), "light.wgsl").unwrap_err();
    assert!(err.message.contains(&format!("is {} bytes; the limit is {MAX_FILE_BYTES}", MAX_FILE_BYTES + 1)), "{err}");
}

/// The shadow lab, which these tests exercise.
fn shadow_lab() -> Lab {
    Lab::from_name("shadow").expect("the shadow lab is registered")
}

/// Every task of every lab, from the manifests.
fn task_count() -> usize {
    let count = shadelab_grade::manifest::load_tasks(&workspace_root().join("tasks")).unwrap().len();
    assert!(count >= 10, "the labs' tasks: {count}");
    count
}

/// A manifest judged on a view its lab does not have, and a scene of a lab nobody registered,
/// are refused when the tasks load, each naming the file and what is wrong.
#[test]
fn manifests_are_checked_against_their_lab() {
    let tasks_folder = scratch("tasks");
    let tasks = tasks_folder.path().to_owned();
    common::copy_dir(&workspace_root().join("tasks"), &tasks);
    let manifest = tasks.join("normalmap-4.1.json");
    let text = std::fs::read_to_string(&manifest).unwrap();
    std::fs::write(&manifest, text.replacen("\"direction\"", "\"shadow_term\"", 1)).unwrap();
    let error = shadelab_grade::manifest::load_tasks(&tasks).unwrap_err().to_string();
    assert!(
        error.contains("normalmap-4.1.json") && error.contains("the normalmap lab has no ShadowTerm view"),
        "{error}"
    );

    std::fs::write(&manifest, &text).unwrap();
    let scene = tasks.join("scenes/normalmap.json");
    let scene_text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, scene_text.replacen("\"lab\": \"normalmap\"", "\"lab\": \"bumps\"", 1)).unwrap();
    let error = shadelab_grade::manifest::load_tasks(&tasks).unwrap_err().to_string();
    assert!(error.contains("normalmap.json") && error.contains("unknown lab `bumps`"), "{error}");
}

/// The report without what differs from one run to the next (times).
fn without_times(mut value: serde_json::Value) -> serde_json::Value {
    match &mut value {
        serde_json::Value::Object(fields) => {
            fields.retain(|k, _| !k.ends_with("_ms"));
            for v in fields.values_mut() {
                *v = without_times(v.take());
            }
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(|v| *v = without_times(v.take())),
        _ => {}
    }
    value
}

#[test]
fn a_grader_that_lets_go_of_what_it_made_grades_the_same() {
    // Tasks of two labs whose views draw three scenes each: keeping nine renderers, the
    // one-submission grader drops and makes renderers again between them, and its hints
    // render the known mistakes.
    let options = GradeOptions {
        hidden: true,
        only: ["envmap-3.3", "shadow-2.4", "shadow-pcf", "shadow-2.5"].map(String::from).to_vec(),
        ..GradeOptions::default()
    };
    let handout = Submission::open(&workspace_root().join("shaders")).unwrap();
    let [every, one] = [Keep::EverySubmission, Keep::OneSubmission].map(|keep| {
        let mut grader = Grader::new(gpu(), &workspace_root()).unwrap().with_keep(keep);
        without_times(serde_json::to_value(grader.grade(&handout, &options)).unwrap())
    });
    assert!(every["tasks"].as_array().unwrap().iter().all(|t| t["passed"] == false && !t["diagnosis"].is_null()));
    assert_eq!(every, one);
}

#[test]
fn flags_that_would_do_nothing_are_refused_and_help_gives_the_exit_codes() {
    let grade = |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_shadelab-grade")).args(args).output().unwrap();
    let solutions = workspace_root().join("solutions");
    let solutions = solutions.to_str().unwrap();
    for args in [
        &[solutions, "--jobs", "2"][..],
        &[solutions, "--timeout", "9"],
        &["--batch", solutions, "--out", "/nonexistent/out", "--json", "r.json"],
        &["--batch", solutions, "--out", "/nonexistent/out", "--cache", "c"],
    ] {
        let o = grade(args);
        assert_eq!(o.status.code(), Some(2), "{args:?} is refused");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("cannot be used with")
                || String::from_utf8_lossy(&o.stderr).contains("--batch <ROOT>"),
            "{args:?}: says why"
        );
    }
    let help = grade(&["--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("Exit codes: 0 every task passes"));
}

/// The body of `function` in `text`, replaced by `edit` of it.
fn edit_function(text: &str, function: &str, edit: impl Fn(&str) -> String) -> String {
    let at = text.find(&format!("fn {function}(")).unwrap();
    let end = at + text[at..].find("\n}").unwrap() + 2;
    format!("{}{}{}", &text[..at], edit(&text[at..end]), &text[end..])
}

#[test]
fn a_task_whose_function_the_compiler_refuses_is_not_judged_and_the_others_are() {
    let mut grader = Grader::new(gpu(), &workspace_root()).unwrap();
    let options = GradeOptions {
        hidden: false,
        only: vec!["shadow-2.4".into(), "shadow-2.5".into()],
        out: None,
        skip_hints: true,
        skip_combined: true,
    };
    let grade = |grader: &mut Grader, name: &str, shadow: &str| {
        let folder = scratch(name);
        copy_solutions(folder.path());
        std::fs::write(folder.path().join("shadow/shadow.wgsl"), shadow).unwrap();
        let report = grader.grade(&Submission::open(folder.path()).unwrap(), &options);
        let [a, b] = &report.tasks[..] else { panic!("two tasks: {}", report.table()) };
        (a.clone(), b.clone(), report.table())
    };
    let reference = std::fs::read_to_string(workspace_root().join("solutions/shadow/shadow.wgsl")).unwrap();

    // A correct shadow_coefficient, and an old try of it left at the end of the file.
    let start = reference.find("fn shadow_coefficient(").unwrap();
    let old_try = &reference[start..start + reference[start..].find("\n}").unwrap() + 2];
    let twice = format!("{reference}\n// an old try\n{}\n", old_try.replacen("return 0.0", "return 0.5", 1));
    let (t24, t25, table) = grade(&mut grader, "twice", &twice);
    assert!(
        table.contains("redefinition of `shadow_coefficient`"),
        "the table says what the compiler refuses: {table}"
    );
    assert!(!t24.passed, "Task 2.4 passed with its function defined twice");
    let error = t24.error.as_deref().unwrap_or_default();
    assert!(error.contains("`shadow_coefficient` is defined 2 times in shadow.wgsl"), "{error}");
    assert!(t25.passed, "Task 2.5's function compiles: {:?}", t25.error);
    assert!(
        t25.diagnostics.iter().any(|d| d.contains("redefinition of `shadow_coefficient`")),
        "{:?}",
        t25.diagnostics
    );

    // An error in Task 2.5's function: that task is refused at the line, Task 2.4 judged.
    let broken = edit_function(&reference, "shade", |f| f.replacen("return", "return undefined_term +", 1));
    let line = 1 + broken[..broken.find("undefined_term").unwrap()].matches('\n').count();
    let (t24, t25, _) = grade(&mut grader, "broken-shade", &broken);
    assert!(t24.passed, "Task 2.4 failed for Task 2.5's error: {:?}", t24.error);
    let error = t25.error.as_deref().unwrap_or_default();
    assert!(!t25.passed && error.contains("`shade` does not compile in your file"), "{error}");
    assert!(error.contains(&format!("shadow.wgsl:{line}:")), "the error at line {line}: {error}");
}
