//! Gradescope's autograder: one submission per container, uploaded to
//! `/autograder/submission` as the student's files (often flat, sometimes in folders), results
//! expected in `/autograder/results/results.json` (gradescope-autograders.readthedocs.io,
//! "Autograder Specifications"). [`run`] lays the upload out like `shaders/`, grades it in a
//! child process with a time limit and writes the results, which exist whatever happened to
//! the child. [`kit`] writes the zip an instructor uploads: `setup.sh`, `run_autograder` and
//! the checkout they build and grade with.

use crate::FileError;
use crate::batch::{self, BatchOptions, Scoring};
use crate::zip::Zip;
use shadelab_render::Lab;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// One autograder run.
pub struct Autograder {
    /// The `/autograder` folder (or a folder laid out like it).
    pub dir: PathBuf,
    /// Arguments for the grading child: `--root`, `--tasks`, `--cache`.
    pub child_args: Vec<String>,
    pub timeout: Duration,
    pub tasks: Vec<Scoring>,
}

/// Grades `dir/submission` with `exe` (this program) and writes `dir/results/results.json`.
/// Returns what it wrote. An upload that cannot be laid out gets every test at 0 with why.
pub fn run(exe: &Path, a: &Autograder) -> Result<serde_json::Value, FileError> {
    let work = a.dir.join("work");
    let submission = work.join("submission");
    let _ = std::fs::remove_dir_all(&work);
    let (result, notes) = match lay_out(&a.dir.join("submission"), &submission) {
        Ok(notes) => {
            let options = BatchOptions {
                root: work.clone(),
                out: work.clone(),
                jobs: 1,
                timeout: a.timeout,
                child_args: a.child_args.clone(),
                tasks: a.tasks.clone(),
                shard: None,
            };
            (batch::grade_one(exe, &options, None, &mut None, "submission", &submission, "graded"), notes)
        }
        Err(e) => {
            let outcome = batch::Outcome::Failed(format!("the upload could not be laid out like shaders/ ({e})"));
            let result =
                batch::StudentResult { name: "submission".into(), folder: "submission".into(), outcome, seconds: 0.0 };
            (result, Vec::new())
        }
    };
    let mut results = batch::gradescope(&result, &a.tasks);
    if !notes.is_empty() {
        let output = results["output"].as_str().unwrap_or_default().to_owned();
        results["output"] = format!("{}\n{output}", notes.join("\n")).into();
    }
    write_results(&a.dir, &results)?;
    Ok(results)
}

/// Writes `results` as `dir/results/results.json`.
fn write_results(dir: &Path, results: &serde_json::Value) -> Result<(), FileError> {
    let folder = dir.join("results");
    std::fs::create_dir_all(&folder).map_err(FileError::at(&folder))?;
    let path = folder.join("results.json");
    let text = serde_json::to_string_pretty(results).expect("JSON values serialise");
    std::fs::write(&path, text).map_err(FileError::at(&path))
}

/// Writes the `results.json` of a run that could not grade at all (its tasks do not load, the
/// grader cannot find itself): no test, and why, for the student and the instructor to see.
pub fn write_failure(dir: &Path, why: &str) -> Result<(), FileError> {
    let results = serde_json::json!({
        "score": 0.0,
        "execution_time": 0,
        "output": format!("not graded: {why}"),
        "output_format": "text",
        "test_output_format": "text",
        "test_name_format": "text",
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "extra_data": { "version": batch::EXTRA_DATA_VERSION, "outcome": "failed" },
        "tests": [],
    });
    write_results(dir, &results)
}

/// Copies the lab files of `upload` into `into`, laid out like `shaders/`: each file from
/// `<lab>/<file>` where it is there, else the file of that name nearest the upload's top
/// (every lab file has a name of its own). Links are not followed. Returns a note for each
/// file that is missing.
fn lay_out(upload: &Path, into: &Path) -> Result<Vec<String>, FileError> {
    let mut found = Vec::new();
    find(upload, 0, &mut found);
    found.sort_by_key(|p| (p.components().count(), p.clone()));
    let mut notes = Vec::new();
    for lab in Lab::ALL {
        for name in lab.files() {
            let nested = upload.join(lab.name()).join(name);
            let source = if nested.symlink_metadata().is_ok_and(|m| m.is_file()) {
                Some(nested)
            } else {
                found.iter().find(|p| p.file_name().is_some_and(|n| n == *name)).cloned()
            };
            let target = into.join(lab.name()).join(name);
            std::fs::create_dir_all(target.parent().expect("in a lab folder")).map_err(FileError::at(into))?;
            match source {
                Some(source) => {
                    std::fs::copy(&source, &target).map_err(FileError::at(&source))?;
                }
                None => notes.push(format!("no {name} in the upload (the {} lab's tasks need it)", lab.name())),
            }
        }
    }
    Ok(notes)
}

/// Regular files under `dir`, four folders deep at most, links skipped.
fn find(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let Ok(kind) = entry.file_type() else { continue };
        if kind.is_file() {
            out.push(entry.path());
        } else if kind.is_dir() && depth < 4 {
            find(&entry.path(), depth + 1, out);
        }
    }
}

/// The limits the kit is made for: Gradescope's defaults for an assignment (its
/// "Autograder Settings"): 10 minutes for a whole run, 768 MB of memory, half a virtual CPU.
/// Grading stops well before the run's limit, so that a hanging upload still gets its results.
pub const PLATFORM_LIMITS: &str = "10 minutes a run, 768 MB of memory, 1/2 CPU (Gradescope's defaults)";

/// How long grading one upload may take unless the kit is written with another limit: on
/// half a CPU a whole submission takes about 35 s (the handout, which fails every task and is
/// looked for hints, the longest), so a correct upload never meets it, and a hanging one
/// leaves the run more than 5 of its 10 minutes to write the results.
pub const TIMEOUT: Duration = Duration::from_secs(240);

/// What the kit grades with.
pub struct KitOptions {
    /// The grading's time limit.
    pub timeout: Duration,
    /// Only these tasks (all when empty).
    pub tasks: Vec<String>,
    /// A grader program to put in the kit (this one, built here), which `setup.sh` installs
    /// when it runs on Gradescope's image instead of building one from the checkout.
    pub prebuilt: Option<PathBuf>,
}

impl Default for KitOptions {
    fn default() -> Self {
        Self { timeout: TIMEOUT, tasks: Vec::new(), prebuilt: None }
    }
}

/// Where the kit's files are, from the folder the zip is unpacked into (Gradescope's
/// `/autograder/source`): the checkout, the grader and the reference's renders.
const CHECKOUT_DIR: &str = "shadelab";
const GRADER: &str = "bin/shadelab-grade";
const CACHE: &str = "cache";

/// The `setup.sh` Gradescope runs once, as root, when it builds the image (Ubuntu) from the
/// folder it lies in: Mesa's lavapipe where it is missing; the prebuilt grader when the kit has
/// one that runs on this image, else a grader built from the checkout with its pinned
/// toolchain and `Cargo.lock`; and the reference's renders made once on this image's adapter,
/// so that each submission renders only its own. Grading the handout there too, which fails
/// every task, makes the known mistakes' renders that a hint is looked for among (each
/// container starts from the image, so renders made while grading an upload are not there for
/// the next).
fn setup_script(tasks: &str) -> String {
    format!(
        r#"#!/usr/bin/env bash
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
source="$(cd "$(dirname "$0")" && pwd)"
install_missing() {{
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${{Status}}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${{#missing[@]}} -gt 0 ]; then
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${{missing[@]}}"
  fi
}}
install_missing mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri
grader="$source/{GRADER}"
if "$grader" --version >/dev/null 2>&1; then
  echo "the kit's prebuilt grader runs here: $("$grader" --version)"
else
  if [ -e "$grader" ]; then
    echo "the kit's prebuilt grader does not run here ($(ldd --version | head -n 1)): building one"
  else
    echo "the kit has no prebuilt grader: building one"
  fi
  install_missing gcc libc6-dev curl ca-certificates
  [ -x "$HOME/.cargo/bin/rustup" ] || curl -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal --default-toolchain none
  toolchain=$(sed -n 's/^channel = "\(.*\)"$/\1/p' "$source/{CHECKOUT_DIR}/rust-toolchain.toml")
  (cd "$source/{CHECKOUT_DIR}" && RUSTUP_TOOLCHAIN="$toolchain" "$HOME/.cargo/bin/cargo" build --release --locked -p shadelab-grade)
  mkdir -p "$(dirname "$grader")"
  install -m 755 "$source/{CHECKOUT_DIR}/target/release/shadelab-grade" "$grader"
fi
for shaders in solutions shaders; do
  "$grader" --root "$source/{CHECKOUT_DIR}" --cache "$source/{CACHE}"{tasks} "$source/{CHECKOUT_DIR}/$shaders" > "$source/$shaders.log" || true
done
"#
    )
}

/// The `run_autograder` Gradescope runs per submission, from where it puts it
/// (`/autograder/run_autograder`): the folder it lies in is the autograder's, so that a copy
/// laid out like `/autograder` elsewhere (as the tests lay one out) runs the same.
fn run_script(timeout: Duration, tasks: &str) -> String {
    format!(
        r#"#!/usr/bin/env bash
# Made for {PLATFORM_LIMITS}: grading stops after {timeout} s.
dir="$(cd "$(dirname "$0")" && pwd)"
exec "$dir/source/{GRADER}" gradescope --autograder "$dir" --root "$dir/source/{CHECKOUT_DIR}" --cache "$dir/source/{CACHE}" --timeout {timeout}{tasks}
"#,
        timeout = timeout.as_secs()
    )
}

/// The newest version of the C library's symbols that the program `bytes` names
/// (`GLIBC_2.35` → (2, 35)): the oldest glibc it runs with.
pub fn glibc_needed(bytes: &[u8]) -> Option<(u32, u32)> {
    let tag = b"GLIBC_";
    let number = |b: &[u8]| -> (Option<u32>, usize) {
        let digits = b.iter().take_while(|c| c.is_ascii_digit()).count();
        (std::str::from_utf8(&b[..digits]).ok().and_then(|d| d.parse().ok()), digits)
    };
    (0..bytes.len().saturating_sub(tag.len()))
        .filter(|&i| bytes[i..].starts_with(tag))
        .filter_map(|i| {
            let rest = &bytes[i + tag.len()..];
            let (major, len) = number(rest);
            let minor = rest.get(len).filter(|c| **c == b'.').and_then(|_| number(&rest[len + 1..]).0);
            Some((major?, minor?))
        })
        .max()
}

/// The files of a checkout the autograder builds and grades with.
const CHECKOUT: &[&str] =
    &["Cargo.toml", "Cargo.lock", "rust-toolchain.toml", "crates", "tasks", "solutions", "shaders", "assets"];

/// Writes `setup.sh`, `run_autograder` (grading with `options`), the checkout at `root` and
/// the prebuilt grader, if any, into the zip at `out`. Returns its size in bytes.
pub fn kit(root: &Path, out: &Path, options: &KitOptions) -> Result<u64, FileError> {
    let tasks = if options.tasks.is_empty() { String::new() } else { format!(" --tasks {}", options.tasks.join(",")) };
    let mut zip = Zip::default();
    zip.add("setup.sh", setup_script(&tasks).as_bytes(), true);
    zip.add("run_autograder", run_script(options.timeout, &tasks).as_bytes(), true);
    if let Some(program) = &options.prebuilt {
        zip.add(GRADER, &std::fs::read(program).map_err(FileError::at(program))?, true);
    }
    for entry in CHECKOUT {
        add_tree(&mut zip, root, &root.join(entry))?;
    }
    let bytes = zip.finish();
    let mut file = std::fs::File::create(out).map_err(FileError::at(out))?;
    file.write_all(&bytes).map_err(FileError::at(out))?;
    Ok(bytes.len() as u64)
}

fn add_tree(zip: &mut Zip, root: &Path, path: &Path) -> Result<(), FileError> {
    let meta = path.symlink_metadata().map_err(FileError::at(path))?;
    if meta.is_dir() {
        let mut entries: Vec<PathBuf> =
            std::fs::read_dir(path).map_err(FileError::at(path))?.flatten().map(|e| e.path()).collect();
        entries.sort();
        for entry in entries.iter().filter(|e| e.file_name().is_none_or(|n| n != "target")) {
            add_tree(zip, root, entry)?;
        }
    } else if meta.is_file() {
        let bytes = std::fs::read(path).map_err(FileError::at(path))?;
        let name = Path::new(CHECKOUT_DIR).join(path.strip_prefix(root).expect("under the root"));
        zip.add(&name.to_string_lossy().replace('\\', "/"), &bytes, false);
    }
    Ok(())
}
