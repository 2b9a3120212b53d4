//! The student bundle: the answer key stays out of it, and Check in it grades as the full
//! grader does on the public views.

mod common;

use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::shader::{ItemKind, items};
use shadelab_render::{Gpu, workspace_root};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() { files_under(&path, out) } else { out.push(path) }
    }
}

/// The functions of a WGSL text by name, their text without any whitespace.
fn functions(text: &str) -> BTreeMap<String, String> {
    items(text)
        .into_iter()
        .filter(|i| i.kind == ItemKind::Function)
        .map(|i| (i.name, text[i.range].chars().filter(|c| !c.is_whitespace()).collect()))
        .collect()
}

/// The bundle written into a fresh folder of the calling test's own.
fn bundle(name: &str) -> tempfile::TempDir {
    let dir = common::scratch(&format!("bundle-{name}"));
    let written = shadelab_grade::bundle::write(&workspace_root(), dir.path()).unwrap();
    println!("bundle: {} tasks, {} files, {} bytes", written.tasks, written.files, written.bytes);
    dir
}

#[test]
fn no_answer_is_in_the_bundle() {
    let root = workspace_root();
    let folder = bundle("scan");
    let dir = folder.path();
    assert!(!dir.join("solutions").exists() && !dir.join("tasks/mutations").exists());
    // The editor setup runs the installed commands (there is nothing to build in a bundle),
    // and the types the handout's comments point to are where they say.
    let tasks = std::fs::read_to_string(dir.join(".vscode/tasks.json")).unwrap();
    assert!(tasks.contains("\"command\": \"shadelab-render --check --shaders shaders\""), "{tasks}");
    assert!(!tasks.contains("cargo"), "{tasks}");
    let handout = std::fs::read_to_string(dir.join("shaders/shadow/shadow.wgsl")).unwrap();
    let types = "crates/render/src/passes/types.wgsl";
    assert!(handout.contains(types) && dir.join(types).is_file());

    // Every function of the reference and of the mutation files that is not the handout's own
    // (the framework code the handout shares), with its whitespace removed.
    let mut answers: Vec<(PathBuf, String, String)> = Vec::new();
    let mut sources = Vec::new();
    files_under(&root.join("solutions"), &mut sources);
    files_under(&root.join("tasks/mutations"), &mut sources);
    let mut handout_files = Vec::new();
    files_under(&root.join("shaders"), &mut handout_files);
    let handout: Vec<String> =
        handout_files.iter().flat_map(|f| functions(&std::fs::read_to_string(f).unwrap()).into_values()).collect();
    for source in sources.iter().filter(|p| p.extension().is_some_and(|e| e == "wgsl")) {
        for (name, body) in functions(&std::fs::read_to_string(source).unwrap()) {
            if !handout.contains(&body) {
                answers.push((source.clone(), name, body));
            }
        }
    }
    assert!(answers.len() > 50, "the answers to look for: {}", answers.len());

    let mut shipped = Vec::new();
    files_under(dir, &mut shipped);
    for file in &shipped {
        let bytes = std::fs::read(file).unwrap();
        let text: String = String::from_utf8_lossy(&bytes).chars().filter(|c| !c.is_whitespace()).collect();
        for (source, name, body) in &answers {
            assert!(!text.contains(body.as_str()), "{} holds `{name}` of {}", file.display(), source.display());
        }
        if file.extension().is_some_and(|e| e == "json") && file.parent() == Some(&dir.join("tasks")) {
            let manifest: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
            assert!(manifest["views"].get("hidden").is_none(), "{} lists hidden views", file.display());
        }
    }
}

#[test]
fn check_in_the_bundle_gives_the_full_graders_public_verdicts() {
    let root = workspace_root();
    let folder = bundle("grade");
    let dir = folder.path();
    let gpu = Gpu::headless().unwrap();
    let options = GradeOptions { hidden: false, skip_combined: true, ..Default::default() };
    let (mut full, mut student) = (Grader::new(&gpu, &root).unwrap(), Grader::new(&gpu, dir).unwrap());
    assert_eq!(full.tasks().len(), student.tasks().len());
    for shaders in ["shaders", "solutions"] {
        let submission = Submission::open(&root.join(shaders)).unwrap();
        let (a, b) = (full.grade(&submission, &options), student.grade(&submission, &options));
        for (a, b) in a.tasks.iter().zip(&b.tasks) {
            assert_eq!((&a.id, a.passed, a.score), (&b.id, b.passed, b.score), "{shaders}");
            assert_eq!(a.diagnosis, b.diagnosis, "{shaders} {}: the same hint", a.id);
        }
        println!("{shaders}: {} of {} tasks pass in both", a.tasks.iter().filter(|t| t.passed).count(), a.tasks.len());
    }
}

/// What the page fetches: the index lists every file under the folders it reads, and the
/// bundle read back by it gives the tasks, labs, handout and reference of the folder.
#[test]
fn the_bundle_reads_back_by_its_index() {
    use shadelab_grade::bundle::{Bundle, INDEX};
    use shadelab_render::Lab;
    let folder = bundle("index");
    let dir = folder.path();
    let index = std::fs::read_to_string(dir.join(INDEX)).unwrap();
    let listed: Vec<&str> = index.lines().collect();
    let mut expected = Vec::new();
    for top in ["tasks", "shaders", "assets"] {
        files_under(&dir.join(top), &mut expected);
    }
    expected.push(dir.join(shadelab_grade::reference::PACK));
    let mut expected: Vec<String> =
        expected.iter().map(|p| p.strip_prefix(dir).unwrap().to_string_lossy().replace('\\', "/")).collect();
    expected.sort();
    assert_eq!(listed, expected, "the index lists every file the page reads, sorted");

    let read = Bundle::read(dir).unwrap();
    let ids =
        |tasks: Vec<shadelab_grade::manifest::LoadedTask>| tasks.into_iter().map(|t| t.task.id).collect::<Vec<_>>();
    let on_disk = shadelab_grade::manifest::load_tasks(&dir.join("tasks")).unwrap();
    assert_eq!(ids(read.tasks().unwrap()), ids(on_disk));
    let labs: Vec<Lab> = Lab::ALL
        .iter()
        .copied()
        .filter(|lab| lab.files().iter().all(|f| dir.join("shaders").join(lab.name()).join(f).is_file()))
        .filter(|lab| dir.join(format!("tasks/scenes/{}.json", lab.name())).is_file())
        .collect();
    assert!(!labs.is_empty());
    assert_eq!(read.labs(), labs);
    for lab in labs {
        for name in lab.files() {
            let on_disk = std::fs::read_to_string(dir.join("shaders").join(lab.name()).join(name)).unwrap();
            assert_eq!(read.handout(lab, name).unwrap(), on_disk);
        }
        read.reference().unwrap().lab(lab).expect("the reference of every lab of the bundle");
    }
    assert!(matches!(read.text("tasks/none.json"), Err(shadelab_grade::bundle::BundleError::Missing(_))));
}
