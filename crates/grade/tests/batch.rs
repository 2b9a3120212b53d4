//! Batch mode over a small class: every submission gets a row, a hang is killed at the time
//! limit and reported as a timeout, the reports and the HTML pages (with working image links)
//! are written.

mod common;

use common::{conforms, copy_dir};

use indicatif::ProgressBar;
use shadelab_grade::batch::{self, BatchOptions, Outcome, Scoring, Shard, StudentResult, total};
use shadelab_grade::manifest::load_tasks;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::Gpu;
use shadelab_render::workspace_root;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The program each submission is graded by: the grader itself, with its requests passed
/// through, except that the request for the folder named `loops-forever` is never passed on:
/// a process of the child's writes its id to `pid` and sleeps for an hour, on any machine, so
/// the time limit is what ends it.
fn grader_that_hangs_on_loops_forever(dir: &Path, pid: &Path) -> PathBuf {
    let script = dir.join("grade-or-hang");
    common::write_program(
        &script,
        format!(
            "#!/bin/sh\nwhile IFS= read -r line; do\n  case \"$line\" in *loops-forever*) exec sh -c 'echo $$ > \"$1\"; exec sleep 3600' sh '{}';; esac\n  printf '%s\\n' \"$line\"\ndone | '{}' \"$@\"\n",
            pid.display(),
            env!("CARGO_BIN_EXE_shadelab-grade")
        )
        .as_bytes(),
        0o755,
    );
    script
}

/// Whether process `pid` still runs (a zombie, killed but not yet reaped, does not).
fn running(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .is_ok_and(|stat| stat.rsplit_once(')').is_some_and(|(_, rest)| !rest.trim_start().starts_with('Z')))
}

fn options(class: &Path, out: &Path, timeout: Duration, tasks: &[&str]) -> BatchOptions {
    BatchOptions {
        root: class.to_owned(),
        out: out.to_owned(),
        jobs: 2,
        timeout,
        child_args: ["--tasks", &tasks.join(","), "--public"].map(String::from).to_vec(),
        tasks: load_tasks(&workspace_root().join("tasks"))
            .unwrap()
            .iter()
            .filter(|t| tasks.contains(&t.task.id.as_str()))
            .map(|t| Scoring::of(t, false))
            .collect(),
        shard: None,
    }
}

/// A class with a correct, a wrong and a hostile submission: a row per student, results by
/// Gradescope's specification, pages whose images exist. The limit is far above what any of
/// them takes, on any machine: the next test is the one about the limit.
#[test]
fn a_class_is_graded_with_one_row_per_student() {
    let base = common::scratch("batch");
    let (class, out) = (base.path().join("class"), base.path().join("out"));
    let root = workspace_root();
    copy_dir(&root.join("solutions"), &class.join("ada"));
    copy_dir(&root.join("shaders"), &class.join("Grace Hopper"));
    std::fs::create_dir_all(class.join("mallory/shadow")).unwrap();
    std::os::unix::fs::symlink("/etc/passwd", class.join("mallory/shadow/light.wgsl")).unwrap();
    std::fs::write(class.join("not-a-folder.txt"), "ignored").unwrap();
    // A name a spreadsheet would run as a formula, with a comma, quotes and a carriage return.
    let hostile = "=HYPERLINK(\"evil.example\",\"y\")\r";
    std::fs::create_dir_all(class.join(hostile)).unwrap();

    let options = options(&class, &out, Duration::from_secs(3600), &["shadow-2.5", "envmap-3.3"]);
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_shadelab-grade"));
    let results = batch::run(&exe, &options, &ProgressBar::hidden()).unwrap();
    for r in &results {
        println!("{:<14} {:.1} s {:?}", r.name, r.seconds, std::mem::discriminant(&r.outcome));
        assert!(matches!(r.outcome, Outcome::Graded(_)), "{}: {:?}", r.name, r.outcome);
    }

    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    // A row per student with an id a gradebook import can match and the points per task.
    assert_eq!(rows[0], "student,id,status,tasks_passed,score,max_score,seconds,envmap-3.3,shadow-2.5");
    // The hostile name: text, not a formula, and its carriage return inside the quotes.
    assert!(csv.starts_with(&format!("{}\n\"'=HYPERLINK(\"\"evil.example\"\",\"\"y\"\")\r\",", rows[0])), "{csv}");
    let rows: Vec<&str> = csv.split('\n').filter(|r| !r.is_empty()).skip(2).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert!(rows[0].starts_with("Grace Hopper,grace-hopper,graded,0,0.000,2,"), "{csv}");
    assert!(rows[0].ends_with(",0.000,0.000"), "{csv}");
    assert!(rows[1].starts_with("ada,ada,graded,2,2.000,2,") && rows[1].ends_with(",1.000,1.000"), "{csv}");
    assert!(rows[2].starts_with("mallory,mallory,graded,0,0.000,2,"), "{csv}");

    // Gradescope's format: a test per task (public views only here), each valid by the spec.
    let read = |folder: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join(folder).join("results.json")).unwrap()).unwrap()
    };
    for folder in ["ada", "grace-hopper", "mallory"] {
        conforms(&read(folder));
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ada/report.json")).unwrap()).unwrap();
    assert_eq!(report["schema_version"], shadelab_grade::Report::SCHEMA_VERSION);
    let log = std::fs::read_to_string(out.join("ada/grader.log")).unwrap();
    assert!(!log.contains("XDG_RUNTIME_DIR"), "no Mesa noise in the grader's log: {log}");
    let results = read("ada");
    assert_eq!(total(&results), 2.0);
    assert_eq!(results["tests"].as_array().unwrap().len(), 2);
    assert!(results["tests"].as_array().unwrap().iter().all(|t| t["score"] == 1.0 && t["max_score"] == 1.0));
    let grace = read("grace-hopper");
    // The handout's black lookup: the picture is described, the placeholder named among the
    // mistakes that give it.
    let output = grace["tests"][0]["output"].as_str().unwrap();
    assert!(output.contains("every pixel has the same direction"), "{grace}");
    assert!(output.contains("still the handout's black placeholder"), "{grace}");

    // Every image a page shows exists next to it.
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    for folder in ["ada", "grace-hopper", "mallory"] {
        assert!(index.contains(&format!("href=\"{folder}/index.html\"")), "{folder} missing from the index");
        let page_path: PathBuf = out.join(folder).join("index.html");
        let page = std::fs::read_to_string(&page_path).unwrap();
        for src in page.split("<img src=\"").skip(1).map(|s| &s[..s.find('"').unwrap()]) {
            assert!(out.join(folder).join(src).is_file(), "{folder}: broken image {src}");
        }
        if folder == "ada" || folder == "grace-hopper" {
            assert!(page.matches("<img").count() >= 3 * 2, "{folder}: student, reference and diff for each view");
        }
    }
}

/// What the time limit guarantees, whatever the machine's speed: a submission whose grading
/// never ends is stopped once the configured limit has passed and not long after (the child
/// sleeps for an hour), its processes are killed (not left running), and it is reported as
/// timed out: a row, results with every test at 0 and the reason, a page.
#[test]
fn a_submission_that_never_finishes_is_killed_at_the_limit_and_reported() {
    let base = common::scratch("batch-hang");
    let (class, out) = (base.path().join("class"), base.path().join("out"));
    copy_dir(&workspace_root().join("solutions"), &class.join("loops-forever"));
    let pid_file = base.path().join("pid");
    let timeout = Duration::from_secs(3);
    let options = options(&class, &out, timeout, &["shadow-2.5", "envmap-3.3"]);
    let exe = grader_that_hangs_on_loops_forever(base.path(), &pid_file);
    let results = batch::run(&exe, &options, &ProgressBar::hidden()).unwrap();
    let [hung] = &results[..] else { panic!("one student: {results:?}") };
    println!("{} {:.1} s with a limit of {timeout:?}", hung.name, hung.seconds);
    assert!(matches!(hung.outcome, Outcome::Timeout), "{:?}", hung.outcome);
    let limit = timeout.as_secs_f64();
    assert!(hung.seconds >= limit && hung.seconds < 2.0 * limit, "{} s for a limit of {limit} s", hung.seconds);
    let pid: u32 = std::fs::read_to_string(&pid_file).expect("the hang began").trim().parse().unwrap();
    // A killed process ends when the kernel next schedules it, which on a loaded machine can be
    // a moment after the batch returns; one left running would sleep for the hour.
    let killed_by = std::time::Instant::now() + Duration::from_secs(5);
    while running(pid) && std::time::Instant::now() < killed_by {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        !running(pid),
        "the hanging submission's process {pid} still runs: it should have been killed with its child"
    );

    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(csv.lines().nth(1).unwrap().starts_with("loops-forever,loops-forever,timeout,0,0.000,2,"), "{csv}");
    let hung: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("loops-forever/results.json")).unwrap()).unwrap();
    conforms(&hung);
    assert_eq!(total(&hung), 0.0);
    assert!(hung["output"].as_str().unwrap().contains("ran out of time"), "{hung}");
    let tests = hung["tests"].as_array().unwrap();
    assert!(tests.len() == 2 && tests.iter().all(|t| t["score"] == 0.0 && t["max_score"] == 1.0), "{hung}");
    assert!(std::fs::read_to_string(out.join("index.html")).unwrap().contains("href=\"loops-forever/index.html\""));
}

#[test]
fn hidden_views_show_after_publishing_and_extra_credit_counts_beyond_the_maximum() {
    let root = workspace_root();
    let gpu = Gpu::headless().unwrap();
    let mut grader = Grader::new(&gpu, &root).unwrap();
    let task = grader.tasks().iter().find(|t| t.task.id == "shadow-pcf").unwrap().clone();
    assert!(task.task.extra_credit, "the lab's extra task");
    let options =
        GradeOptions { hidden: true, only: vec!["shadow-pcf".into()], skip_combined: true, ..Default::default() };
    let report = grader.grade(&Submission::open(&root.join("solutions")).unwrap(), &options);
    let result = StudentResult {
        name: "ada".into(),
        folder: "ada".into(),
        outcome: Outcome::Graded(Box::new(report)),
        seconds: 3.2,
    };
    let scoring = Scoring::of(&task, true);
    let results = batch::gradescope(&result, std::slice::from_ref(&scoring));
    conforms(&results);
    let tests = results["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 2, "public and hidden views: {results}");
    assert_eq!(
        (tests[0]["visibility"].as_str(), tests[1]["visibility"].as_str()),
        (Some("visible"), Some("after_published"))
    );
    assert!(tests.iter().all(|t| t["max_score"] == 0.0), "extra credit: {results}");
    let (public, hidden) = (scoring.public as f64, scoring.hidden as f64);
    let expected = [public, hidden].map(|n| (task.task.points * n / (public + hidden) * 1000.0).round() / 1000.0);
    assert_eq!([tests[0]["score"].as_f64().unwrap(), tests[1]["score"].as_f64().unwrap()], expected);
    assert_eq!(total(&results), expected[0] + expected[1], "beyond a maximum of {}", Scoring::maximum(&[scoring]));
    assert!(
        tests[1]["output"].as_str().unwrap().lines().count() >= hidden as usize,
        "a line per hidden view and output"
    );
}

/// A class graded in four shards and merged gives what one batch gives: the same rows, the
/// same results, the same student folders.
#[test]
fn four_shards_merged_equal_one_batch() {
    let base_folder = common::scratch("shards");
    let base = base_folder.path();
    let root = workspace_root();
    let class = base.join("class");
    for (name, from) in [
        ("ada", "solutions"),
        ("Émilie du Châtelet", "solutions"),
        ("grace", "shaders"),
        ("linus", "shaders"),
        ("mary", "solutions"),
    ] {
        copy_dir(&root.join(from).join("envmap"), &class.join(name).join("envmap"));
    }
    let tasks: Vec<Scoring> = load_tasks(&root.join("tasks"))
        .unwrap()
        .iter()
        .filter(|t| t.task.id == "envmap-3.1")
        .map(|t| Scoring::of(t, false))
        .collect();
    let options = |out: &str, shard: Option<Shard>| BatchOptions {
        root: class.clone(),
        out: base.join(out),
        jobs: 2,
        timeout: Duration::from_secs(120),
        child_args: ["--tasks", "envmap-3.1", "--public"].map(String::from).to_vec(),
        tasks: tasks.clone(),
        shard,
    };
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_shadelab-grade"));
    let whole = batch::run(&exe, &options("whole", None), &ProgressBar::hidden()).unwrap();
    let passed: Vec<bool> = whole
        .iter()
        .map(|r| match &r.outcome {
            Outcome::Graded(report) => report.all_passed(),
            other => panic!("{}: {other:?}", r.name),
        })
        .collect();
    assert_eq!(passed, [true, false, false, true, true], "ada, grace, linus, mary, Émilie (in byte order)");
    let mut shards = Vec::new();
    let mut graded = 0;
    for index in 1..=4 {
        let name = format!("shard-{index}");
        graded +=
            batch::run(&exe, &options(&name, Some(Shard { index, count: 4 })), &ProgressBar::hidden()).unwrap().len();
        shards.push(base.join(name));
    }
    assert_eq!(graded, whole.len(), "every student in exactly one shard");
    let merged = batch::merge(&shards, &base.join("merged")).unwrap();
    assert_eq!(
        merged.iter().map(|r| &r.folder).collect::<Vec<_>>(),
        whole.iter().map(|r| &r.folder).collect::<Vec<_>>()
    );

    // Timings differ from run to run; everything else is the same.
    let without_seconds = |dir: &str| -> Vec<String> {
        let csv = std::fs::read_to_string(base.join(dir).join("summary.csv")).unwrap();
        csv.lines()
            .map(|l| {
                let mut fields: Vec<&str> = l.split(',').collect();
                fields.remove(6);
                fields.join(",")
            })
            .collect()
    };
    assert_eq!(without_seconds("merged"), without_seconds("whole"));
    let class = |dir: &str| std::fs::read_to_string(base.join(dir).join("class.json")).unwrap();
    assert_eq!(class("merged"), class("whole"), "the class at a glance of the shards merged is the batch's");
    assert!(class("whole").contains("\"failed\": 2"), "grace and linus fail: {}", class("whole"));
    for r in &whole {
        let results = |dir: &str| {
            let mut v: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(base.join(dir).join(&r.folder).join("results.json")).unwrap(),
            )
            .unwrap();
            v.as_object_mut().unwrap().remove("execution_time");
            v
        };
        assert_eq!(results("merged"), results("whole"), "{}", r.name);
        assert!(base.join("merged").join(&r.folder).join("report.json").is_file());
    }
    assert!("5/4".parse::<Shard>().is_err() && "0/4".parse::<Shard>().is_err() && "2/4".parse::<Shard>().is_ok());
}

/// What Gradescope shows is plain text, so a message quoting WGSL (`vec3<f32>`) or holding `&`
/// and backticks reaches the student as written; the tests are numbered in the labs' order
/// (the extra task after its lab's last), named without their ids, tagged with their lab, and
/// the summary counts only what a student sees before the grades are published.
#[test]
fn results_are_plain_text_numbered_in_the_labs_order_and_say_only_what_is_visible() {
    let root = workspace_root();
    let tasks = load_tasks(&root.join("tasks")).unwrap();
    let scorings = Scoring::all(&tasks, true);
    let numbers: Vec<&str> = scorings.iter().map(|s| s.number.as_str()).collect();
    assert_eq!(
        numbers,
        ["1.1", "2.1", "2.2", "2.3", "2.4", "2.5", "2.6", "3.1", "3.2", "3.3", "4.1", "4.2", "4.3"],
        "{scorings:?}"
    );
    assert_eq!(scorings.iter().find(|s| s.id == "shadow-pcf").map(|s| s.number.as_str()), Some("2.6"));

    let quoted = "`light.wgsl:3:9`: cannot build `vec3<f32>` from `vec2<f32>` & <b>1.0</b>";
    let task = tasks.iter().find(|t| t.task.id == "shadow-2.4").unwrap();
    let mut failed = shadelab_grade::report::TaskReport::new(&task.task);
    failed.error = Some(quoted.to_owned());
    let report = shadelab_grade::Report {
        schema_version: shadelab_grade::Report::SCHEMA_VERSION,
        submission: "ada".into(),
        adapter: "lavapipe".into(),
        tasks: vec![failed],
    };
    let result = StudentResult {
        name: "ada".into(),
        folder: "ada".into(),
        outcome: Outcome::Graded(Box::new(report)),
        seconds: 1.0,
    };
    let scoring: Vec<Scoring> = scorings.into_iter().filter(|s| s.id == "shadow-2.4").collect();
    let results = batch::gradescope(&result, &scoring);
    conforms(&results);
    for test in results["tests"].as_array().unwrap() {
        assert_eq!((test["output_format"].as_str(), test["name_format"].as_str()), (Some("text"), Some("text")));
        assert!(test["output"].as_str().unwrap().contains(quoted), "the message as written: {test}");
        assert_eq!(test["number"], "2.4");
        assert!(
            test["name"].as_str().unwrap().starts_with("Task 2.4: ")
                && !test["name"].as_str().unwrap().contains("shadow-2.4"),
            "{test}"
        );
        assert_eq!(test["tags"], serde_json::json!(["shadow"]));
        assert_eq!(test["extra_data"]["task"], "shadow-2.4");
    }
    assert_eq!(results["output_format"], "text");
    let public = scoring[0].points * scoring[0].public as f64 / (scoring[0].public + scoring[0].hidden) as f64;
    let summary = results["output"].as_str().unwrap();
    assert!(summary.starts_with(&format!("0 of {} points on the public views", batch::points(public))), "{summary}");
    assert_eq!(results["extra_data"]["adapter"], "lavapipe");
}
