//! Helpers shared by the grader's tests.

use shadelab_grade::manifest::LoadedTask;
use shadelab_grade::mutation::Mutation;
use shadelab_render::shader::splice;
use shadelab_render::workspace_root;
use std::path::{Path, PathBuf};

/// A fresh, empty folder of the calling test's own, removed when the handle drops: tests
/// running at once, or one after another in the same process, never share or inherit one.
#[allow(dead_code, reason = "not every test binary needs a scratch folder")]
pub fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("shadelab-{name}-")).tempdir().expect("a temporary folder")
}

/// Copies a folder tree (a submission, a lab folder); a test fails when it cannot.
/// Writes a program (a script) to `path` with the permissions `mode`, without this process ever
/// holding it open for writing: another test's thread that forks meanwhile would carry the
/// open file into its child until that child execs, and running the program then fails with
/// "Text file busy". A `cp` process writes it instead.
#[allow(dead_code, reason = "not every test binary runs a program it wrote")]
pub fn write_program(path: &Path, text: &[u8], mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    let draft = path.with_extension("draft");
    std::fs::write(&draft, text).unwrap();
    let copied = std::process::Command::new("cp").arg(&draft).arg(path).status().unwrap();
    assert!(copied.success(), "cp {} {}", draft.display(), path.display());
    std::fs::remove_file(&draft).unwrap();
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).unwrap();
}

pub fn copy_dir(from: &Path, to: &Path) {
    shadelab_grade::copy_dir(from, to).unwrap();
}

/// A submission under `scratch` (a test's own [`scratch`] folder): the reference with
/// `mutation` swapped in for `task`'s functions. Made once per folder; later calls in the same
/// test find it.
#[allow(dead_code, reason = "not every test binary grades mutations")]
pub fn mutation_submission(scratch: &Path, task: &LoadedTask, mutation: &Mutation) -> PathBuf {
    let t = &task.task;
    let dir = scratch.join(&t.id).join(&mutation.name);
    if !dir.exists() {
        copy_dir(&workspace_root().join("solutions"), &dir);
        let file = dir.join(task.lab().name()).join(&t.file);
        let functions: Vec<&str> = t.functions.iter().map(String::as_str).collect();
        let spliced = splice(&std::fs::read_to_string(&file).unwrap(), &mutation.text, &functions).unwrap();
        std::fs::write(&file, spliced).unwrap();
    }
    dir
}

/// Checks a `results.json` against Gradescope's autograder specification: only its fields,
/// scores within their maxima (a maximum of 0 is extra credit), the statuses and visibilities
/// it names.
#[allow(dead_code, reason = "not every test binary writes Gradescope results")]
pub fn conforms(results: &serde_json::Value) {
    // The specification's fields, every one (gradescope-autograders.readthedocs.io/en/latest/specs/).
    const TOP: &[&str] = &[
        "score",
        "execution_time",
        "output",
        "output_format",
        "test_output_format",
        "test_name_format",
        "visibility",
        "stdout_visibility",
        "extra_data",
        "tests",
        "leaderboard",
    ];
    const TEST: &[&str] = &[
        "score",
        "max_score",
        "status",
        "name",
        "name_format",
        "number",
        "output",
        "output_format",
        "tags",
        "visibility",
        "extra_data",
    ];
    const VISIBILITY: &[&str] = &["visible", "hidden", "after_due_date", "after_published"];
    const FORMAT: &[&str] = &["text", "html", "simple_format", "md", "ansi"];
    let top = results.as_object().unwrap();
    assert!(top.keys().all(|k| TOP.contains(&k.as_str())), "{results}");
    assert!(top["execution_time"].is_u64() && top["output"].is_string() && top["extra_data"].is_object());
    // A student would see a top-level score before the hidden tests are published; only a run
    // that graded nothing, and so has no test to total, gives one (its 0).
    let tests = top["tests"].as_array().unwrap();
    assert!(
        !top.contains_key("score") || (tests.is_empty() && top["score"] == 0.0),
        "no top-level score: Gradescope totals the tests it shows: {results}"
    );
    for v in ["visibility", "stdout_visibility"] {
        assert!(VISIBILITY.contains(&top[v].as_str().unwrap()), "{v}: {results}");
    }
    for f in ["output_format", "test_output_format", "test_name_format"] {
        assert!(FORMAT.contains(&top[f].as_str().unwrap()), "{f}: {results}");
    }
    let shown = top["tests"].as_array().unwrap().iter().filter(|t| t["visibility"] == "visible");
    let (seen, seen_max) =
        shown.fold((0.0, 0.0), |(s, m), t| (s + t["score"].as_f64().unwrap(), m + t["max_score"].as_f64().unwrap()));
    let output = top["output"].as_str().unwrap();
    assert!(
        output.contains(&format!(
            "{} of {} points",
            shadelab_grade::batch::points(seen),
            shadelab_grade::batch::points(seen_max)
        )) || output.contains("not graded")
            || !output.contains("points"),
        "the summary counts only the visible tests ({seen} of {seen_max}): {output}"
    );
    for test in top["tests"].as_array().unwrap() {
        let t = test.as_object().unwrap();
        assert!(t.keys().all(|k| TEST.contains(&k.as_str())), "{test}");
        let (score, max) = (t["score"].as_f64().unwrap(), t["max_score"].as_f64().unwrap());
        assert!(score >= 0.0 && (max == 0.0 || score <= max + 1e-9), "{test}");
        assert!(["passed", "failed"].contains(&t["status"].as_str().unwrap()), "{test}");
        assert!(VISIBILITY.contains(&t["visibility"].as_str().unwrap()), "{test}");
        assert!(t["name"].is_string() && t["output"].is_string() && t["number"].is_string(), "{test}");
        assert!(t["tags"].as_array().is_some_and(|tags| tags.iter().all(serde_json::Value::is_string)), "{test}");
        for f in ["name_format", "output_format"] {
            assert!(FORMAT.contains(&t[f].as_str().unwrap()), "{f}: {test}");
        }
    }
}
