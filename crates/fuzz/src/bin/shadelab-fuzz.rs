//! Fuzzes the shader path with mutated lab files and prints how far each case got.
//!
//! Cases run in child processes (`--worker`), one line per case on their stdout; the parent
//! kills a child whose case outlives `--timeout-ms` (an endless loop naga accepts) and starts
//! a new one after it, and counts a child that dies mid-case as an abort. Exit codes: 0 no
//! panic, abort or unpositioned diagnostic; 1 some; 2 usage or setup error.

use clap::Parser;
use shadelab_fuzz::shaders::{Corpus, Harness, Operator, Outcome};
use shadelab_render::{Gpu, workspace_root};
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Write};
use std::path::PathBuf;
use std::process::{Child, Command, ExitCode, Stdio};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(
    name = "shadelab-fuzz",
    version,
    about = "Fuzz the shader path (read, parse, validate, pipeline, render), or the scene and task JSON loaders",
    after_help = "Exit codes: 0 no panic, abort or unpositioned diagnostic; 1 some; 2 usage or setup error."
)]
struct Args {
    /// What to fuzz: student shaders, or the scenes and task manifests an instructor writes.
    #[arg(long, value_enum, default_value_t = Target::Shaders)]
    target: Target,
    /// Number of cases.
    #[arg(long, default_value_t = 10_000)]
    cases: u64,
    /// Seed: the same seed and case number give the same input.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Child processes at once.
    #[arg(long, default_value_t = std::thread::available_parallelism().map_or(1, |n| n.get() as u64))]
    jobs: u64,
    /// A case still running after this long is stopped and counted as a time-limit case.
    #[arg(long, default_value_t = 5_000)]
    timeout_ms: u64,
    /// Write the counts and the notable cases as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Run cases `from..to` in this process, printing one line each (used by the parent).
    #[arg(long, hide = true)]
    worker: bool,
    /// The worker's first case.
    #[arg(long, hide = true, default_value_t = 0)]
    from: u64,
    /// The case after the worker's last.
    #[arg(long, hide = true, default_value_t = 0)]
    to: u64,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Target {
    Shaders,
    Data,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match (args.target, args.worker) {
        (Target::Data, _) => data(&args),
        (Target::Shaders, true) => worker(&args),
        (Target::Shaders, false) => parent(&args),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

/// Runs cases in this process: `ready`, then per case `start N` and `done N OUTCOME POSITIONED
/// NEAR MILLIS` (or `panic N MESSAGE`).
fn worker(args: &Args) -> Result<ExitCode, String> {
    let corpus = Corpus::load(&workspace_root())?;
    let gpu = Gpu::headless().map_err(|e| e.to_string())?;
    let mut harness = Harness::new(&gpu)?;
    // Panics are reported on stdout with the case; the default hook's stderr text is noise.
    std::panic::set_hook(Box::new(|_| {}));
    let mut out = std::io::stdout().lock();
    let mut say = |line: String| {
        let _ = writeln!(out, "{line}");
        let _ = out.flush();
    };
    say("ready".into());
    for index in args.from..args.to {
        let case = corpus.case(args.seed, index);
        say(format!("start {index}"));
        let started = Instant::now();
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| harness.run(&case))) {
            Ok(r) => say(format!(
                "done {index} {} {} {} {:.1}",
                r.outcome.name(),
                r.positioned,
                r.near_edit,
                started.elapsed().as_secs_f64() * 1e3
            )),
            Err(payload) => {
                let message = payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                    .unwrap_or_default();
                say(format!("panic {index} {}", message.replace('\n', " ")));
                harness = Harness::new(&gpu)?;
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The JSON loaders, in this process: they touch no device and cannot loop, so a panic is the
/// only failure a child process would add, and `catch_unwind` counts it here.
fn data(args: &Args) -> Result<ExitCode, String> {
    use shadelab_fuzz::data::{Corpus, Harness, Mutation, Outcome};
    let tasks = workspace_root().join("tasks");
    let corpus = Corpus::load(&tasks)?;
    let scratch = std::env::temp_dir().join(format!("shadelab-fuzz-data-{}", std::process::id()));
    let harness = Harness::new(&tasks, &scratch)?;
    std::panic::set_hook(Box::new(|_| {}));
    let started = Instant::now();
    // Per mutation: loaded, refused, unplaced, panicked.
    let mut counts: BTreeMap<Mutation, [u64; 4]> = BTreeMap::new();
    let mut notable: Vec<serde_json::Value> = Vec::new();
    for index in 0..args.cases {
        let case = corpus.case(args.seed, index);
        let outcome = harness.run(&case);
        let slot = match &outcome {
            Outcome::Loaded => 0,
            Outcome::Refused => 1,
            Outcome::Unplaced(_) => 2,
            Outcome::Panicked(_) => 3,
        };
        counts.entry(case.mutation).or_default()[slot] += 1;
        if let Outcome::Unplaced(message) | Outcome::Panicked(message) = &outcome
            && notable.len() < 20
        {
            notable.push(serde_json::json!({
                "case": index, "mutation": case.mutation.name(), "file": case.file.display().to_string(),
                "field": case.field, "panicked": slot == 3, "message": message,
            }));
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    let seconds = started.elapsed().as_secs_f64();
    let total = counts.values().fold([0u64; 4], |a, c| [a[0] + c[0], a[1] + c[1], a[2] + c[2], a[3] + c[3]]);
    println!("{} cases (seed {}) of scenes and task manifests in {seconds:.1} s", args.cases, args.seed);
    println!("{:<16} {:>8} {:>8} {:>9} {:>8}", "mutation", "loaded", "refused", "unplaced", "panics");
    for (m, c) in &counts {
        println!("{:<16} {:>8} {:>8} {:>9} {:>8}", m.name(), c[0], c[1], c[2], c[3]);
    }
    println!("{:<16} {:>8} {:>8} {:>9} {:>8}", "all", total[0], total[1], total[2], total[3]);
    for n in &notable {
        println!("  {n}");
    }
    if let Some(path) = &args.json {
        let by_mutation: serde_json::Map<String, serde_json::Value> = counts
            .iter()
            .map(|(m, c)| {
                let row = serde_json::json!({"loaded": c[0], "refused": c[1], "unplaced": c[2], "panics": c[3]});
                (m.name().to_owned(), row)
            })
            .collect();
        let json = serde_json::json!({
            "cases": args.cases, "seed": args.seed, "seconds": seconds,
            "loaded": total[0], "refused": total[1], "unplaced": total[2], "panics": total[3],
            "by_mutation": by_mutation, "notable": notable,
        });
        let text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?;
        std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(if total[2] == 0 && total[3] == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

/// One case as the parent saw it.
#[derive(Clone, Debug)]
struct Record {
    index: u64,
    operator: Operator,
    outcome: Outcome,
    positioned: bool,
    near_edit: bool,
    millis: f64,
    note: String,
}

fn parent(args: &Args) -> Result<ExitCode, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?;
    let corpus = Arc::new(Corpus::load(&workspace_root())?);
    let records = Arc::new(Mutex::new(Vec::new()));
    let timeout = Duration::from_millis(args.timeout_ms);
    let started = Instant::now();
    let jobs = args.jobs.clamp(1, args.cases.max(1));
    let chunk = args.cases.div_ceil(jobs);
    let handles: Vec<_> = (0..jobs)
        .map(|j| {
            let range = (j * chunk)..((j + 1) * chunk).min(args.cases);
            let (exe, corpus, records, seed) = (exe.clone(), Arc::clone(&corpus), Arc::clone(&records), args.seed);
            std::thread::spawn(move || drive(&exe, &corpus, seed, range, timeout, &records))
        })
        .collect();
    for h in handles {
        h.join().map_err(|_| "a driver thread panicked".to_owned())??;
    }
    let seconds = started.elapsed().as_secs_f64();
    let mut records = Arc::try_unwrap(records).expect("drivers are done").into_inner().expect("not poisoned");
    records.sort_by_key(|r| r.index);
    let summary = Summary::new(&records, seconds, args);
    print!("{}", summary.table(&records));
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&summary.json(&records)).map_err(|e| e.to_string())?;
        std::fs::write(path, json).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(if summary.clean() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

fn spawn_worker(exe: &std::path::Path, seed: u64, from: u64, to: u64) -> Result<Child, String> {
    Command::new(exe)
        .args(["--worker", "--seed", &seed.to_string(), "--from", &from.to_string(), "--to", &to.to_string()])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| format!("cannot start a worker: {e}"))
}

/// Runs `range` through child processes, restarting after a case that hangs or kills one.
fn drive(
    exe: &std::path::Path,
    corpus: &Corpus,
    seed: u64,
    range: std::ops::Range<u64>,
    timeout: Duration,
    records: &Mutex<Vec<Record>>,
) -> Result<(), String> {
    let record = |r: Record| records.lock().expect("not poisoned").push(r);
    let mut next = range.start;
    while next < range.end {
        let mut child = spawn_worker(exe, seed, next, range.end)?;
        let stdout = child.stdout.take().expect("stdout is piped");
        let (lines, inbox) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if lines.send(line).is_err() {
                    break;
                }
            }
        });
        // Device creation and the first pipelines take a while; a case gets `timeout`.
        match inbox.recv_timeout(Duration::from_secs(120)) {
            Ok(line) if line == "ready" => {}
            other => {
                let _ = child.kill();
                return Err(format!("a worker did not start: {other:?}"));
            }
        }
        let mut current: Option<(u64, Instant)> = None;
        loop {
            let wait = if current.is_some() { timeout } else { Duration::from_secs(120) };
            match inbox.recv_timeout(wait) {
                Ok(line) => {
                    let mut words = line.splitn(3, ' ');
                    let (kind, index) = (words.next().unwrap_or(""), words.next().and_then(|w| w.parse().ok()));
                    let rest = words.next().unwrap_or("");
                    let Some(index) = index else { continue };
                    // Regenerating a case only for its operator: not for `start` lines.
                    let operator = || corpus.case(seed, index).operator;
                    match kind {
                        "start" => current = Some((index, Instant::now())),
                        "done" => {
                            let f: Vec<&str> = rest.split(' ').collect();
                            record(Record {
                                index,
                                operator: operator(),
                                outcome: f.first().and_then(|n| Outcome::from_name(n)).unwrap_or(Outcome::Abort),
                                positioned: f.get(1) == Some(&"true"),
                                near_edit: f.get(2) == Some(&"true"),
                                millis: f.get(3).and_then(|m| m.parse().ok()).unwrap_or(0.0),
                                note: String::new(),
                            });
                            current = None;
                            next = index + 1;
                        }
                        "panic" => {
                            record(Record {
                                index,
                                operator: operator(),
                                outcome: Outcome::Panic,
                                positioned: false,
                                near_edit: false,
                                millis: 0.0,
                                note: rest.to_owned(),
                            });
                            current = None;
                            next = index + 1;
                        }
                        _ => {}
                    }
                }
                Err(RecvTimeoutError::Timeout) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    if let Some((index, since)) = current {
                        record(Record {
                            index,
                            operator: corpus.case(seed, index).operator,
                            outcome: Outcome::TimeLimit,
                            positioned: true,
                            near_edit: true,
                            millis: since.elapsed().as_secs_f64() * 1e3,
                            note: String::new(),
                        });
                        next = index + 1;
                    }
                    break;
                }
                Err(RecvTimeoutError::Disconnected) => {
                    let status = child.wait().map_err(|e| e.to_string())?;
                    if let Some((index, since)) = current {
                        record(Record {
                            index,
                            operator: corpus.case(seed, index).operator,
                            outcome: Outcome::Abort,
                            positioned: false,
                            near_edit: false,
                            millis: since.elapsed().as_secs_f64() * 1e3,
                            note: format!("worker exited: {status}"),
                        });
                        next = index + 1;
                    } else if next < range.end {
                        return Err(format!("a worker exited between cases: {status}"));
                    }
                    break;
                }
            }
        }
    }
    Ok(())
}

struct Summary {
    outcomes: BTreeMap<String, usize>,
    cases: usize,
    seconds: f64,
    seed: u64,
    timeout_ms: u64,
    rejected: usize,
    positioned: usize,
    near_edit: usize,
}

impl Summary {
    fn new(records: &[Record], seconds: f64, args: &Args) -> Self {
        let mut outcomes = BTreeMap::new();
        for r in records {
            *outcomes.entry(r.outcome.name()).or_insert(0) += 1;
        }
        let rejected: Vec<&Record> = records.iter().filter(|r| matches!(r.outcome, Outcome::Rejected(_))).collect();
        Self {
            outcomes,
            cases: records.len(),
            seconds,
            seed: args.seed,
            timeout_ms: args.timeout_ms,
            rejected: rejected.len(),
            positioned: rejected.iter().filter(|r| r.positioned).count(),
            near_edit: rejected.iter().filter(|r| r.near_edit).count(),
        }
    }

    fn count(&self, outcome: Outcome) -> usize {
        self.outcomes.get(&outcome.name()).copied().unwrap_or(0)
    }

    fn clean(&self) -> bool {
        self.count(Outcome::Panic) == 0 && self.count(Outcome::Abort) == 0 && self.positioned == self.rejected
    }

    fn table(&self, records: &[Record]) -> String {
        let mut columns: Vec<String> = self.outcomes.keys().cloned().collect();
        columns.sort();
        let mut s = format!("{:<18}", "operator");
        for c in &columns {
            s += &format!(" {:>20}", c);
        }
        s.push('\n');
        for op in Operator::ALL {
            s += &format!("{:<18}", op.name());
            for c in &columns {
                let n = records.iter().filter(|r| r.operator == *op && &r.outcome.name() == c).count();
                s += &format!(" {n:>20}");
            }
            s.push('\n');
        }
        s += &format!("{:<18}", "all");
        for c in &columns {
            s += &format!(" {:>20}", self.outcomes[c]);
        }
        let accepted: Vec<f64> = records.iter().filter(|r| r.outcome == Outcome::Accepted).map(|r| r.millis).collect();
        let hung: Vec<f64> = records.iter().filter(|r| r.outcome == Outcome::TimeLimit).map(|r| r.millis).collect();
        s += &format!(
            "\n\n{} cases (seed {}) in {:.1} s ({:.1} cases/s)\n\
             rejected {}: {} with a position inside the file, {} within 3 lines of the edit ({:.1}%)\n\
             accepted cases: median {:.1} ms; {}\n\
             panics {}, aborts {}\n",
            self.cases,
            self.seed,
            self.seconds,
            self.cases as f64 / self.seconds,
            self.rejected,
            self.positioned,
            self.near_edit,
            100.0 * self.near_edit as f64 / self.rejected.max(1) as f64,
            median(&accepted),
            if hung.is_empty() {
                format!("no case reached the time limit ({} ms)", self.timeout_ms)
            } else {
                format!(
                    "time-limit cases stopped after {:.0} ms on average (limit {} ms)",
                    hung.iter().sum::<f64>() / hung.len() as f64,
                    self.timeout_ms
                )
            },
            self.count(Outcome::Panic),
            self.count(Outcome::Abort),
        );
        for r in records.iter().filter(|r| matches!(r.outcome, Outcome::Panic | Outcome::Abort) || !r.positioned) {
            s += &format!("  case {} ({}): {} {}\n", r.index, r.operator.name(), r.outcome.name(), r.note);
        }
        s
    }

    fn json(&self, records: &[Record]) -> serde_json::Value {
        let notable: Vec<_> = records
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Panic | Outcome::Abort) || !r.positioned)
            .map(|r| serde_json::json!({"case": r.index, "operator": r.operator.name(), "outcome": r.outcome.name(), "note": r.note}))
            .collect();
        serde_json::json!({
            "cases": self.cases,
            "seed": self.seed,
            "seconds": self.seconds,
            "timeout_ms": self.timeout_ms,
            "outcomes": self.outcomes,
            "rejected": self.rejected,
            "rejected_with_position": self.positioned,
            "rejected_near_edit": self.near_edit,
            "notable": notable,
        })
    }
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}
