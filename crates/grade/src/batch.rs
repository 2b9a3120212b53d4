//! Grading a class: `ROOT/<student>/` folders, graded in parallel by child processes with a
//! time limit per submission, so one submission's crash or endless loop never stops the rest.
//! Each job keeps its child (a [`Server`]) from one submission to the next, so the class pays
//! for starting a grader (device, tasks, reference, compiled pipelines) once per job; a child
//! that runs past the limit is killed and the next submission gets a new one. The children
//! share an on-disk cache of reference renders.
//!
//! Writes, under the output folder: `summary.csv`; per student `<student>/report.json` (the
//! grader's report), `<student>/results.json` (Gradescope's format) and the images; and a
//! static HTML report, `index.html` with a row per student and a page per student; and the
//! class at a glance ([`Class`]): `class.html`, `class.json`, `class.csv`, `mistakes.csv`.

use crate::FileError;
use crate::class::Class;
use crate::format::{STYLE, csv_field, escape};
use crate::grader::slug;
use crate::report::Report;
use crate::results::picture_in_folder;
pub use crate::results::{Outcome, Scoring, StudentResult};
use std::collections::VecDeque;
use std::fmt::Write as _;
use std::io::{BufRead as _, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct BatchOptions {
    pub root: PathBuf,
    pub out: PathBuf,
    pub jobs: usize,
    pub timeout: Duration,
    /// Extra arguments for every child (`--public`, `--tasks ...`, `--root ...`).
    pub child_args: Vec<String>,
    /// The tasks the children grade, as they are scored.
    pub tasks: Vec<Scoring>,
    /// Grade only this slice of the class; [`merge`] joins the slices' outputs.
    pub shard: Option<Shard>,
}

/// The `index`-th (from 1) of `count` disjoint slices of a class: every `count`-th student in
/// name order, so that slices are about the same size and each student is in exactly one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    /// `I/N` with 1 <= I <= N.
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s.split_once('/').ok_or_else(|| format!("`{s}`: a shard is I/N, e.g. 2/4"))?;
        let (index, count) = (i.trim().parse::<usize>(), n.trim().parse::<usize>());
        match (index, count) {
            (Ok(index), Ok(count)) if (1..=count).contains(&index) => Ok(Self { index, count }),
            _ => Err(format!("`{s}`: a shard is I/N with 1 <= I <= N")),
        }
    }
}

impl Shard {
    fn takes(self, position: usize) -> bool {
        position % self.count == self.index - 1
    }
}

/// The student folders under `root`, sorted, with unique file-name-safe output names.
pub fn students(root: &Path) -> Result<Vec<(String, PathBuf, String)>, FileError> {
    let mut found: Vec<(String, PathBuf)> = std::fs::read_dir(root)
        .map_err(FileError::at(root))?
        .filter_map(Result::ok)
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .filter(|(name, _)| !name.starts_with('.'))
        .collect();
    found.sort();
    let mut used = std::collections::HashSet::new();
    Ok(found
        .into_iter()
        .map(|(name, path)| {
            let base = match slug(&name) {
                s if s.is_empty() => "student".to_owned(),
                s => s,
            };
            let mut folder = base.clone();
            let mut n = 2;
            while !used.insert(folder.clone()) {
                folder = format!("{base}-{n}");
                n += 1;
            }
            (name, path, folder)
        })
        .collect())
}

/// Grades every student with `exe` (this program) and writes the reports.
pub fn run(
    exe: &Path,
    options: &BatchOptions,
    progress: &indicatif::ProgressBar,
) -> Result<Vec<StudentResult>, FileError> {
    // Folder names are made for the whole class, so that every shard names a student alike.
    let students: Vec<_> = students(&options.root)?
        .into_iter()
        .enumerate()
        .filter(|(i, _)| options.shard.is_none_or(|s| s.takes(*i)))
        .map(|(_, s)| s)
        .collect();
    std::fs::create_dir_all(&options.out).map_err(FileError::at(&options.out))?;
    let cache = options.out.join(".cache");
    progress.set_length(students.len() as u64);
    let queue = Arc::new(Mutex::new(students.into_iter().enumerate().collect::<VecDeque<_>>()));
    let results = Arc::new(Mutex::new(Vec::new()));
    std::thread::scope(|scope| {
        for _ in 0..options.jobs.max(1) {
            let (queue, results) = (Arc::clone(&queue), Arc::clone(&results));
            let cache = &cache;
            scope.spawn(move || {
                let mut server = None;
                loop {
                    let Some((index, (name, path, folder))) = queue.lock().unwrap().pop_front() else { break };
                    progress.set_message(name.clone());
                    let result = grade_one(exe, options, Some(cache), &mut server, &name, &path, &folder);
                    results.lock().unwrap().push((index, result));
                    progress.inc(1);
                }
            });
        }
    });
    let mut results = Arc::try_unwrap(results).expect("workers are done").into_inner().unwrap();
    results.sort_by_key(|(i, _)| *i);
    let results: Vec<StudentResult> = results.into_iter().map(|(_, r)| r).collect();
    write_outputs(&options.out, &results, &options.tasks)?;
    Ok(results)
}

/// One submission for a [`Server`]: where it is and where its report and images go. `id`
/// ends the reply, so that nothing a submission makes the grader print can pass for it.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Request {
    pub id: String,
    pub submission: PathBuf,
    pub json: PathBuf,
    pub images: PathBuf,
}

impl Request {
    /// The line the server writes to its standard error when it is done with this request.
    pub fn done_line(&self) -> String {
        format!("shadelab-grade done {}", self.id)
    }
}

/// A grader child process (`exe --serve`) that grades the requests written to its standard
/// input one by one. Its standard error carries its log and, after each request, the
/// request's [`Request::done_line`]. Dropping it kills the child and any process it started
/// (it leads a process group of its own).
pub struct Server {
    child: Child,
    stdin: ChildStdin,
    lines: Receiver<String>,
}

impl Server {
    fn start(exe: &Path, options: &BatchOptions, cache: Option<&Path>) -> Result<Self, String> {
        let mut command = Command::new(exe);
        command.arg("--serve");
        #[cfg(unix)]
        std::os::unix::process::CommandExt::process_group(&mut command, 0);
        if let Some(cache) = cache {
            command.arg("--cache").arg(cache);
        }
        let mut child = command
            .args(&options.child_args)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start the grader: {e}"))?;
        let (stdin, stderr) = match (child.stdin.take(), child.stderr.take()) {
            (Some(stdin), Some(stderr)) => (stdin, stderr),
            _ => return Err("the grader started without its pipes".into()),
        };
        let (send, lines) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in std::io::BufReader::new(stderr).lines() {
                let Ok(line) = line else { break };
                if send.send(line).is_err() {
                    break;
                }
            }
        });
        Ok(Self { child, stdin, lines })
    }

    /// How the child ended (`signal: 6 (SIGABRT)`, `exit status: 2`), once it has, waiting at
    /// most `limit` for it; `None` while it still runs.
    fn exit_status(&mut self, limit: Duration) -> Option<std::process::ExitStatus> {
        let until = Instant::now() + limit;
        loop {
            match self.child.try_wait() {
                Ok(Some(status)) => return Some(status),
                Ok(None) if Instant::now() < until => std::thread::sleep(Duration::from_millis(10)),
                _ => return None,
            }
        }
    }

    fn send(&mut self, request: &Request) -> std::io::Result<()> {
        let line = serde_json::to_string(request).expect("a request serialises");
        writeln!(self.stdin, "{line}")?;
        self.stdin.flush()
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        #[cfg(unix)]
        if let Ok(group) = i32::try_from(self.child.id()) {
            // SAFETY: kill(2) with a negative pid signals that process group: the child's own,
            // made at its start; it touches no memory of this process.
            unsafe { libc::kill(-group, libc::SIGKILL) };
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A request id no submission can know in advance.
fn request_id() -> String {
    use std::hash::{BuildHasher, Hasher};
    static COUNT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed));
    h.write_u128(std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default().as_nanos());
    format!("{:016x}{:08x}", h.finish(), std::process::id())
}

/// Grades one submission with `server` (started from `exe`, this program, when there is none)
/// within the batch's time limit; its report, images and log go to `<out>/<folder>/`. A
/// server that runs out of time or dies is dropped, and the next submission starts another.
pub(crate) fn grade_one(
    exe: &Path,
    options: &BatchOptions,
    cache: Option<&Path>,
    server: &mut Option<Server>,
    name: &str,
    path: &Path,
    folder: &str,
) -> StudentResult {
    let started = Instant::now();
    let dir = options.out.join(folder);
    let json = dir.join("report.json");
    let log_path = dir.join("grader.log");
    let outcome = (|| {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        let _ = std::fs::remove_file(&json);
        let mut log = std::fs::File::create(&log_path).map_err(|e| e.to_string())?;
        let request =
            Request { id: request_id(), submission: path.to_owned(), json: json.clone(), images: dir.join("images") };
        // A kept server may have died since its last submission: one new one is tried.
        let mut sent = false;
        for _ in 0..2 {
            let running = match server {
                Some(running) => running,
                None => server.insert(Server::start(exe, options, cache)?),
            };
            if running.send(&request).is_ok() {
                sent = true;
                break;
            }
            *server = None;
        }
        if !sent {
            return Err("cannot send the submission to the grader".to_owned());
        }
        let done = request.done_line();
        // How the child ended, when it ended before it was done.
        let mut ended = None;
        while let Some(running) = server.as_mut() {
            match running.lines.recv_timeout(options.timeout.saturating_sub(started.elapsed())) {
                Ok(line) if line == done => break,
                Ok(line) => {
                    let _ = writeln!(log, "{line}");
                }
                Err(RecvTimeoutError::Timeout) => {
                    *server = None;
                    return Ok(Outcome::Timeout);
                }
                // The child ended (a crash): how is its exit status; what it said is in the log.
                Err(RecvTimeoutError::Disconnected) => {
                    ended = running.exit_status(options.timeout.saturating_sub(started.elapsed()));
                    *server = None;
                }
            }
        }
        match std::fs::read_to_string(&json).ok().and_then(|t| serde_json::from_str::<Report>(&t).ok()) {
            Some(report) => Ok(Outcome::Graded(Box::new(report))),
            None => {
                let log = std::fs::read_to_string(&log_path).unwrap_or_default();
                let last = log.lines().rev().find(|l| !l.trim().is_empty());
                Ok(Outcome::Failed(match (ended, last) {
                    (Some(status), Some(last)) => {
                        format!("the grader ended without a report ({status}); its last words: {last}")
                    }
                    (Some(status), None) => format!("the grader ended without a report ({status})"),
                    (None, last) => last.unwrap_or("no report written").to_owned(),
                }))
            }
        }
    })()
    .unwrap_or_else(Outcome::Failed);
    StudentResult {
        name: name.to_owned(),
        folder: folder.to_owned(),
        outcome,
        seconds: started.elapsed().as_secs_f64(),
    }
}

/// `summary.csv` (a row per student: an id an LMS gradebook import can match, the points per
/// task), and per student `results.json` and `index.html`, then the class's `index.html`.
fn write_outputs(out: &Path, results: &[StudentResult], tasks: &[Scoring]) -> Result<(), FileError> {
    let write = |path: PathBuf, text: String| std::fs::write(&path, text).map_err(FileError::at(&path));
    let task_ids: Vec<String> = tasks.iter().map(|t| t.id.clone()).collect();
    let mut csv = format!(
        "student,id,status,tasks_passed,score,max_score,seconds{}\n",
        task_ids.iter().map(|t| format!(",{t}")).collect::<String>()
    );
    for r in results {
        let (status, passed, columns) = match &r.outcome {
            Outcome::Graded(report) => {
                let cols: String = task_ids
                    .iter()
                    .map(|id| match report.tasks.iter().find(|t| &t.id == id) {
                        Some(t) => format!(",{:.3}", t.earned()),
                        None => ",".to_owned(),
                    })
                    .collect();
                ("graded", report.tasks.iter().filter(|t| t.passed).count(), cols)
            }
            Outcome::Timeout => ("timeout", 0, ",0.000".repeat(task_ids.len())),
            Outcome::Failed(_) => ("error", 0, ",0.000".repeat(task_ids.len())),
        };
        let results_json = gradescope(r, tasks);
        let score = total(&results_json);
        writeln!(
            csv,
            "{},{},{status},{passed},{score:.3},{},{:.1}{columns}",
            csv_field(&r.name),
            csv_field(&r.folder),
            Scoring::maximum(tasks),
            r.seconds
        )
        .unwrap();
        let json = serde_json::to_string_pretty(&results_json).expect("JSON values serialise");
        write(out.join(&r.folder).join("results.json"), json)?;
        write(out.join(&r.folder).join("student.json"), serde_json::to_string(r).expect("a result serialises"))?;
        write(out.join(&r.folder).join("index.html"), student_page(r))?;
    }
    write(out.join("summary.csv"), csv)?;
    write(out.join("scoring.json"), serde_json::to_string_pretty(tasks).expect("scoring serialises"))?;
    write(out.join("index.html"), index_page(results, &task_ids))?;
    let class = Class::of(results, tasks);
    write(out.join("class.json"), serde_json::to_string_pretty(&class).expect("statistics serialise"))?;
    write(out.join("class.csv"), class.tasks_csv())?;
    write(out.join("mistakes.csv"), class.mistakes_csv())?;
    write(out.join("class.html"), class.page())?;
    Ok(())
}

#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error(transparent)]
    Io(#[from] FileError),
    #[error("{}: {source}", path.display())]
    Json { path: PathBuf, source: serde_json::Error },
    #[error("{} graded other tasks than {}: merge shards of one run", .0.display(), .1.display())]
    Mismatch(PathBuf, PathBuf),
    #[error("{0} is in more than one shard")]
    Twice(String),
}

/// Joins the outputs of a class graded in shards (`--shard I/N` into one folder each) into
/// `out`: the students' folders, and one summary, set of results and HTML report, as one
/// unsharded run writes them.
pub fn merge(shards: &[PathBuf], out: &Path) -> Result<Vec<StudentResult>, MergeError> {
    let read = |path: PathBuf| -> Result<String, MergeError> {
        Ok(std::fs::read_to_string(&path).map_err(FileError::at(&path))?)
    };
    let mut tasks: Option<(PathBuf, Vec<Scoring>)> = None;
    let mut results: Vec<StudentResult> = Vec::new();
    std::fs::create_dir_all(out).map_err(FileError::at(out))?;
    for shard in shards {
        let path = shard.join("scoring.json");
        let scoring: Vec<Scoring> =
            serde_json::from_str(&read(path.clone())?).map_err(|source| MergeError::Json { path, source })?;
        match &tasks {
            Some((first, known)) if *known != scoring => {
                return Err(MergeError::Mismatch(shard.clone(), first.clone()));
            }
            Some(_) => {}
            None => tasks = Some((shard.clone(), scoring)),
        }
        let entries = std::fs::read_dir(shard).map_err(FileError::at(shard))?;
        let mut folders: Vec<PathBuf> =
            entries.flatten().map(|e| e.path()).filter(|p| p.join("student.json").is_file()).collect();
        folders.sort();
        for folder in folders {
            let path = folder.join("student.json");
            let result: StudentResult =
                serde_json::from_str(&read(path.clone())?).map_err(|source| MergeError::Json { path, source })?;
            if results.iter().any(|r| r.folder == result.folder) {
                return Err(MergeError::Twice(result.name));
            }
            crate::copy_dir(&folder, &out.join(&result.folder))?;
            results.push(result);
        }
    }
    results.sort_by(|a, b| a.name.cmp(&b.name));
    let tasks = tasks.map(|(_, t)| t).unwrap_or_default();
    write_outputs(out, &results, &tasks)?;
    Ok(results)
}

/// The version of what `results.json`'s `extra_data` holds, raised when a field changes
/// meaning or goes away.
pub const EXTRA_DATA_VERSION: u32 = 1;

/// Gradescope's autograder `results.json` (gradescope-autograders.readthedocs.io, "Autograder
/// Specifications"): per task a test for its public views, visible, and one for its hidden
/// views, shown `after_published`; each view that passes in every output earns an equal share
/// of the task's points (all of them only when the task passes, without partial credit). Extra
/// credit tests have a `max_score` of 0, so what they earn counts beyond the maximum. A
/// submission that timed out or crashed gets every test at 0 with the reason.
///
/// Every text is plain (`text` formats: WGSL's `vec3<f32>` is not a tag), the tests are
/// numbered in the labs' order and tagged with their lab, the summary line counts only what a
/// student sees before the grades are published, and `extra_data` holds per view its figures
/// for an instructor's export.
pub fn gradescope(r: &StudentResult, tasks: &[Scoring]) -> serde_json::Value {
    let report = match &r.outcome {
        Outcome::Graded(report) => Some(report.as_ref()),
        _ => None,
    };
    let not_graded = match &r.outcome {
        Outcome::Graded(_) => None,
        Outcome::Timeout => Some("grading ran out of time (does a loop in your shaders run for very long?)".to_owned()),
        Outcome::Failed(why) => Some(format!("grading failed: {why}")),
    };
    let mut tests = Vec::new();
    for s in tasks {
        let t = report.and_then(|report| report.tasks.iter().find(|t| t.id == s.id));
        let views = (s.public + s.hidden).max(1) as f64;
        for (hidden, count) in [(false, s.public), (true, s.hidden)] {
            if count == 0 {
                continue;
            }
            let share = s.points * count as f64 / views;
            let mut output = String::new();
            let mut passing = 0;
            match (t, &not_graded) {
                (Some(t), _) => {
                    for line in t.error.iter().chain(&t.diagnostics) {
                        writeln!(output, "{line}").unwrap();
                    }
                    passing = t.views_passing(Some(hidden)).0;
                    if !s.partial_credit && !t.passed {
                        passing = 0;
                    }
                    for v in t.views.iter().filter(|v| v.hidden == hidden) {
                        let verdict = if v.isolated.passed {
                            "pass".to_owned()
                        } else {
                            v.feedback.clone().unwrap_or_else(|| "differs from the reference".to_owned())
                        };
                        writeln!(output, "view `{}` ({}): {verdict}", v.view, v.output).unwrap();
                    }
                    if !hidden {
                        for line in t.hint_lines() {
                            writeln!(output, "{line}").unwrap();
                        }
                    }
                }
                (None, Some(why)) => writeln!(output, "not graded: {why}").unwrap(),
                (None, None) => writeln!(output, "not graded: the task was not in the report").unwrap(),
            }
            let score = s.points * passing as f64 / views;
            let figures: Vec<serde_json::Value> = t
                .iter()
                .flat_map(|t| &t.views)
                .filter(|v| v.hidden == hidden)
                .map(|v| serde_json::json!({ "view": v.view, "output": v.output, "scores": v.isolated }))
                .collect();
            tests.push(serde_json::json!({
                "name": format!("{}{}", s.title, if hidden { " (hidden views)" } else { "" }),
                "name_format": "text",
                "number": s.number,
                "score": round(score),
                "max_score": if s.extra_credit { 0.0 } else { round(share) },
                "status": if passing == count { "passed" } else { "failed" },
                "output": output,
                "output_format": "text",
                "tags": [s.lab],
                "visibility": if hidden { "after_published" } else { "visible" },
                "extra_data": { "task": s.id, "hidden": hidden, "views": figures },
            }));
        }
    }
    // What a student sees before publication: the visible tests, whose maxima add up to what
    // the public views are worth.
    let shown = tests.iter().filter(|t| t["visibility"] == "visible");
    let (seen, seen_max) = shown.fold((0.0, 0.0), |(score, max), t| {
        (score + t["score"].as_f64().unwrap_or_default(), max + t["max_score"].as_f64().unwrap_or_default())
    });
    let output = match &not_graded {
        Some(why) => why.clone(),
        None if tasks.iter().any(|s| s.hidden > 0) => format!(
            "{} of {} points on the public views; the hidden views' points are shown when the grades are published",
            points(seen),
            points(seen_max)
        ),
        None => format!("{} of {} points", points(seen), points(seen_max)),
    };
    let outcome = match &r.outcome {
        Outcome::Graded(_) => "graded",
        Outcome::Timeout => "timeout",
        Outcome::Failed(_) => "failed",
    };
    // No top-level score: Gradescope then totals the tests itself, and shows a student only
    // the tests they may see.
    serde_json::json!({
        "execution_time": r.seconds.round() as u64,
        "output": output,
        "output_format": "text",
        "test_output_format": "text",
        "test_name_format": "text",
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "extra_data": {
            "version": EXTRA_DATA_VERSION,
            "outcome": outcome,
            "adapter": report.map(|r| r.adapter.clone()),
            "report_schema": report.map(|r| r.schema_version),
        },
        "tests": tests,
    })
}

/// The points of a `results.json`: its tests' scores added up, as Gradescope totals them.
pub fn total(results: &serde_json::Value) -> f64 {
    let tests = results["tests"].as_array().into_iter().flatten();
    round(tests.filter_map(|t| t["score"].as_f64()).sum())
}

/// Points as a student reads them: to three decimals, without trailing zeros ("0.833", "2").
pub fn points(points: f64) -> String {
    let text = format!("{:.3}", round(points));
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Points to three decimals, as every figure a student sees.
fn round(points: f64) -> f64 {
    (points * 1000.0).round() / 1000.0
}

fn index_page(results: &[StudentResult], task_ids: &[String]) -> String {
    let mut html = format!(
        "<!doctype html><meta charset=utf-8><title>shadelab grades</title><style>{STYLE}</style><h1>shadelab grades</h1><p><a href=\"class.html\">The class at a glance</a>: what the class got wrong, task by task, and similar submissions.</p><table><tr><th>student</th><th>score</th>"
    );
    for id in task_ids {
        write!(html, "<th>{}</th>", escape(id)).unwrap();
    }
    html.push_str("</tr>");
    for r in results {
        write!(html, "<tr><td><a href=\"{}/index.html\">{}</a></td>", escape(&r.folder), escape(&r.name)).unwrap();
        match &r.outcome {
            Outcome::Graded(report) => {
                let score: f64 = report.tasks.iter().map(|t| t.earned()).sum();
                let max: f64 = report.tasks.iter().filter(|t| !t.extra_credit).map(|t| t.points).sum();
                write!(html, "<td>{score:.2} / {max}</td>").unwrap();
                for id in task_ids {
                    match report.tasks.iter().find(|t| &t.id == id) {
                        Some(t) => write!(html, "<td class={0}>{0}</td>", t.verdict().as_str()).unwrap(),
                        None => html.push_str("<td></td>"),
                    }
                }
            }
            Outcome::Timeout => write!(html, "<td class=error colspan={}>timeout</td>", task_ids.len() + 1).unwrap(),
            Outcome::Failed(why) => {
                write!(html, "<td class=error colspan={}>error: {}</td>", task_ids.len() + 1, escape(why)).unwrap()
            }
        }
        html.push_str("</tr>");
    }
    html.push_str("</table>");
    html
}

fn student_page(r: &StudentResult) -> String {
    let mut html = format!(
        "<!doctype html><meta charset=utf-8><title>{0}</title><style>{STYLE}</style><p><a href=\"../index.html\">all students</a></p><h1>{0}</h1>",
        escape(&r.name)
    );
    let Outcome::Graded(report) = &r.outcome else {
        write!(html, "<p class=error>{}</p>", escape(&format!("{:?}", r.outcome))).unwrap();
        return html;
    };
    for t in &report.tasks {
        let class = t.verdict().as_str();
        let points = format!("{:.2} of {} points{}", t.earned(), t.points, if t.extra_credit { ", extra" } else { "" });
        write!(html, "<h2 class={class}>{} — {} ({points})</h2>", escape(&t.id), escape(&t.title)).unwrap();
        for line in t.error.iter().chain(&t.diagnostics).chain(&t.hint_lines()) {
            write!(html, "<pre>{}</pre>", escape(line)).unwrap();
        }
        for v in &t.views {
            let verdict = if v.isolated.passed { "pass" } else { "fail" };
            write!(
                html,
                "<h3 class={verdict}>{}{} ({}): {verdict}, mean error {}, differing {:.2}%</h3>",
                escape(&v.view),
                if v.hidden { " (hidden)" } else { "" },
                escape(&v.output),
                escape(&v.isolated.unit.show(v.isolated.mean_error)),
                v.isolated.differing_fraction * 100.0
            )
            .unwrap();
            if let Some(f) = &v.feedback {
                write!(html, "<p>{}</p>", escape(f)).unwrap();
            }
            if let Some(images) = &v.images {
                for (path, label) in images.iter().zip(["student", "reference", "difference"]) {
                    // Links relative to this page, which sits next to the images folder.
                    write!(
                        html,
                        "<figure><img src=\"{}\" alt=\"{label}\"><figcaption>{label}</figcaption></figure>",
                        escape(&picture_in_folder(path))
                    )
                    .unwrap();
                }
            }
        }
    }
    html
}
