//! Batch mode over a small class: every submission gets a row, a hang becomes a timeout, the
//! reports and the HTML pages (with working image links) are written.

mod common;

use common::copy_dir;

use indicatif::ProgressBar;
use shadelab_grade::batch::{self, BatchOptions, Outcome};
use shadelab_render::workspace_root;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The program each submission is graded by: the grader itself, except for the folder named
/// `loops-forever`, whose child never finishes on any machine (it sleeps for an hour), so the
/// time limit is what ends it.
fn grader_that_hangs_on_loops_forever(dir: &std::path::Path) -> PathBuf {
    let script = dir.join("grade-or-hang");
    std::fs::write(
        &script,
        format!(
            "#!/bin/sh\ncase \"$1\" in *loops-forever*) exec sleep 3600;; esac\nexec '{}' \"$@\"\n",
            env!("CARGO_BIN_EXE_shadelab-grade")
        ),
    )
    .unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755)).unwrap();
    script
}

#[test]
fn a_class_is_graded_with_one_row_per_student_and_hangs_time_out() {
    let base = std::env::temp_dir().join(format!("shadelab-batch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (class, out) = (base.join("class"), base.join("out"));
    let root = workspace_root();
    copy_dir(&root.join("solutions"), &class.join("ada"));
    copy_dir(&root.join("shaders"), &class.join("Grace Hopper"));
    copy_dir(&root.join("solutions"), &class.join("loops-forever"));
    std::fs::create_dir_all(class.join("mallory/shadow")).unwrap();
    std::os::unix::fs::symlink("/etc/passwd", class.join("mallory/shadow/light.wgsl")).unwrap();
    std::fs::write(class.join("not-a-folder.txt"), "ignored").unwrap();

    // An honest submission takes a few seconds here (see the printed times); the limit is
    // well above that and the hanging one never ends by itself.
    let timeout = Duration::from_secs(30);
    let options = BatchOptions {
        root: class.clone(),
        out: out.clone(),
        jobs: 2,
        timeout,
        child_args: ["--tasks", "shadow-2.5,envmap-3.3", "--public"].map(String::from).to_vec(),
    };
    let started = Instant::now();
    let results = batch::run(&grader_that_hangs_on_loops_forever(&base), &options, &ProgressBar::hidden()).unwrap();
    for r in &results {
        println!("{:<14} {:.1} s {:?}", r.name, r.seconds, std::mem::discriminant(&r.outcome));
    }
    let hung = results.iter().find(|r| r.name == "loops-forever").unwrap();
    assert!(matches!(hung.outcome, Outcome::Timeout), "{:?}", hung.outcome);
    assert!(hung.seconds >= timeout.as_secs_f64() && hung.seconds < timeout.as_secs_f64() + 5.0, "{}", hung.seconds);
    for r in results.iter().filter(|r| r.name != "loops-forever") {
        assert!(r.seconds < timeout.as_secs_f64() / 2.0, "{} took {:.1} s, near the limit", r.name, r.seconds);
    }
    assert!(started.elapsed() < Duration::from_secs(120));

    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "student,status,tasks_passed,score,max_score,seconds,envmap-3.3,shadow-2.5");
    assert_eq!(rows.len(), 5, "{csv}");
    assert!(rows[1].starts_with("Grace Hopper,graded,0,"), "{csv}");
    assert!(rows[2].starts_with("ada,graded,2,2.000,2,") && rows[2].ends_with(",pass,pass"), "{csv}");
    assert!(rows[3].starts_with("loops-forever,timeout,0,"), "{csv}");
    assert!(rows[4].starts_with("mallory,graded,0,") && rows[4].ends_with(",error,error"), "{csv}");

    // Gradescope's format, one test per task.
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ada/results.json")).unwrap()).unwrap();
    assert_eq!(results["score"], 2.0);
    assert_eq!(results["max_score"], 2);
    assert_eq!(results["tests"].as_array().unwrap().len(), 2);
    let grace: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("grace-hopper/results.json")).unwrap()).unwrap();
    // The handout's black lookup: the picture is described, the placeholder named among the
    // mistakes that give it.
    let output = grace["tests"][0]["output"].as_str().unwrap();
    assert!(output.contains("every pixel has the same direction"), "{grace}");
    assert!(output.contains("still the handout's black placeholder"), "{grace}");

    // Every image a page shows exists next to it.
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    for folder in ["ada", "grace-hopper", "loops-forever", "mallory"] {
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
    let _ = std::fs::remove_dir_all(&base);
}
