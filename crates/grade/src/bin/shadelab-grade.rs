//! Grades a submission (a folder laid out like `shaders/`) against the reference.
//!
//! Exit codes: 0 every task passes, 1 some task fails, 2 usage or setup error.

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use shadelab_grade::batch::{self, BatchOptions, Outcome, Scoring};
use shadelab_grade::gradescope::KitOptions;
use shadelab_grade::{GradeOptions, Grader, Keep, Submission};
use shadelab_render::{Gpu, wgpu, workspace_root};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

#[derive(Parser)]
#[command(
    name = "shadelab-grade",
    version,
    about = "Grade shadelab submissions against the reference",
    after_help = "Exit codes: 0 every task passes (for a subcommand: it did what it says), 1 some task \
                  fails, 2 usage or setup error. A submission folder named like a subcommand \
                  (bundle, merge, ...) is written ./bundle.",
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
struct Args {
    #[command(subcommand)]
    command: Option<Command>,
    /// The submission: a folder laid out like shaders/ (a folder per lab: shadow/light.wgsl,
    /// shadow/shadow.wgsl, envmap/envmap.wgsl, normalmap/normalmap.wgsl).
    #[arg(required_unless_present_any = ["batch", "serve"], conflicts_with_all = ["batch", "serve"])]
    submission: Option<PathBuf>,
    /// Grade every folder ROOT/<student>/ (each in its own process, with a time limit) and
    /// write summary.csv, Gradescope results.json files and an HTML report to --out.
    #[arg(long, value_name = "ROOT", requires = "out")]
    batch: Option<PathBuf>,
    /// Grade only the I-th of N disjoint slices of the class (e.g. 2/4), for a job array;
    /// `merge` joins the slices' output folders.
    #[arg(long, value_name = "I/N", requires = "batch")]
    shard: Option<batch::Shard>,
    /// Submissions graded at once in batch mode.
    #[arg(long, requires = "batch", default_value_t = std::thread::available_parallelism().map_or(1, |n| n.get()))]
    jobs: usize,
    /// Seconds one submission may take in batch mode before it is stopped.
    #[arg(long, requires = "batch", default_value_t = 300)]
    timeout: u64,
    /// Keep reference renders here between runs (batch mode keeps them in OUT/.cache).
    #[arg(long, conflicts_with = "batch")]
    cache: Option<PathBuf>,
    /// Only these task ids, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    tasks: Vec<String>,
    /// Grade the public views only (what students may run).
    #[arg(long)]
    public: bool,
    /// Write the report as JSON (batch mode writes each student's into OUT/<student>/).
    #[arg(long, conflicts_with = "batch")]
    json: Option<PathBuf>,
    /// Write student, reference and difference PNGs for every view under this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The checkout holding tasks/, solutions/ and assets/ (default: found automatically).
    #[arg(long)]
    root: Option<PathBuf>,
    /// Render the reference and the known mistakes on this wgpu backend (vulkan, gl, metal,
    /// dx12) while the submission renders on the default one (or WGPU_BACKEND): shows whether
    /// verdicts hold across backends.
    #[arg(long, value_name = "BACKEND")]
    reference_backend: Option<String>,
    /// Batch mode's child: grade the requests read from standard input, one JSON line each,
    /// with one grader (see `batch::Server`).
    #[arg(long, hide = true, conflicts_with = "batch")]
    serve: bool,
    /// The child `--serve` is given one submission only (Gradescope's): it keeps only what that
    /// submission's later tasks use again (see `Keep`).
    #[arg(long, hide = true, requires = "serve")]
    one_submission: bool,
}

fn main() -> ExitCode {
    // SAFETY: first thing in `main`, before any other thread exists.
    unsafe { shadelab_render::quiet_mesa() };
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    match run(Args::parse()) {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

#[derive(clap::Subcommand)]
enum Command {
    /// Write the student bundle: the handout, the tasks with their public views, the assets and
    /// the reference packed for the workbench and Check; no solutions, mutations or hidden views.
    Bundle {
        /// The folder to write (a new or empty one, or an earlier bundle, which is replaced).
        #[arg(long)]
        out: PathBuf,
        /// The checkout to bundle (default: found automatically).
        #[arg(long)]
        root: Option<PathBuf>,
    },
    /// Grade one Gradescope upload: AUTOGRADER/submission (laid out like shaders/ or flat) in a
    /// child process with a time limit, every view, into AUTOGRADER/results/results.json.
    Gradescope {
        /// The autograder folder.
        #[arg(long, default_value = "/autograder")]
        autograder: PathBuf,
        /// The checkout with tasks/, solutions/ and assets/ (default: found automatically).
        #[arg(long)]
        root: Option<PathBuf>,
        /// Keep reference renders here between submissions.
        #[arg(long)]
        cache: Option<PathBuf>,
        /// Only these task ids, comma-separated (default: all).
        #[arg(long, value_delimiter = ',')]
        tasks: Vec<String>,
        /// Seconds the grading may take before it is stopped (the results still name every
        /// test): well below the platform's limit for the whole run.
        #[arg(long, default_value_t = shadelab_grade::gradescope::TIMEOUT.as_secs())]
        timeout: u64,
    },
    /// Join the output folders of a class graded in shards (--batch --shard I/N) into one:
    /// the students' folders, summary.csv, results and the HTML report.
    Merge {
        /// The folder to write.
        #[arg(long)]
        out: PathBuf,
        /// The shards' output folders.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Write the autograder zip to upload to Gradescope: setup.sh, run_autograder and the
    /// checkout they build and grade with.
    Autograder {
        /// The zip to write.
        #[arg(long)]
        zip: PathBuf,
        /// The checkout to pack (default: found automatically).
        #[arg(long)]
        root: Option<PathBuf>,
        /// Seconds grading one upload may take, written into run_autograder: keep it well
        /// below the assignment's timeout on Gradescope (10 minutes by default).
        #[arg(long, default_value_t = shadelab_grade::gradescope::TIMEOUT.as_secs())]
        timeout: u64,
        /// Only these task ids, comma-separated, written into run_autograder (default: all).
        #[arg(long, value_delimiter = ',')]
        tasks: Vec<String>,
        /// Put a grader program in the zip (this one when no PROGRAM is given), which setup.sh
        /// installs where it runs instead of building one from the checkout (minutes).
        #[arg(long, value_name = "PROGRAM", num_args = 0..=1)]
        prebuilt: Option<Option<PathBuf>>,
    },
}

/// Errors end the command with their message (exit code 2); verdicts never do.
type Failure = Box<dyn std::error::Error>;

fn run(args: Args) -> Result<ExitCode, Failure> {
    if let Some(Command::Bundle { out, root }) = &args.command {
        let root = root.clone().unwrap_or_else(workspace_root);
        let written = shadelab_grade::bundle::write(&root, out)?;
        println!(
            "wrote {}: {} tasks, {} files, {:.1} MB",
            out.display(),
            written.tasks,
            written.files,
            written.bytes as f64 / 1e6
        );
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(Command::Merge { out, shards }) = &args.command {
        let results = batch::merge(shards, out)?;
        println!("wrote {}: {} students from {} shards", out.join("index.html").display(), results.len(), shards.len());
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(Command::Autograder { zip, root, timeout, tasks, prebuilt }) = &args.command {
        let root = root.clone().unwrap_or_else(workspace_root);
        // The tasks named must be the checkout's, or every upload would get the same error.
        scoring(&root, tasks, true)?;
        let prebuilt = match prebuilt {
            Some(Some(program)) => Some(program.clone()),
            Some(None) => Some(std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?),
            None => None,
        };
        let options = KitOptions { timeout: Duration::from_secs(*timeout), tasks: tasks.clone(), prebuilt };
        let bytes = shadelab_grade::gradescope::kit(&root, zip, &options)?;
        println!("wrote {}: {:.1} MB", zip.display(), bytes as f64 / 1e6);
        println!(
            "it grades {} with a limit of {timeout} s, made for {}",
            if tasks.is_empty() { "every task".to_owned() } else { tasks.join(", ") },
            shadelab_grade::gradescope::PLATFORM_LIMITS
        );
        match &options.prebuilt {
            Some(program) => println!("{}", prebuilt_note(program)?),
            None => println!("setup.sh builds the grader from the checkout in the zip (--prebuilt puts this one in)"),
        }
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(Command::Gradescope { autograder, root, cache, tasks, timeout }) = &args.command {
        let root = root.clone().unwrap_or_else(workspace_root);
        let mut child_args = vec!["--root".to_owned(), root.display().to_string(), "--one-submission".to_owned()];
        if let Some(cache) = cache {
            child_args.extend(["--cache".to_owned(), cache.display().to_string()]);
        }
        if !tasks.is_empty() {
            child_args.extend(["--tasks".to_owned(), tasks.join(",")]);
        }
        // Whatever stops the run before the upload is graded still leaves a results.json.
        let prepared = scoring(&root, tasks, true).and_then(|scoring| {
            let exe = std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?;
            Ok((scoring, exe))
        });
        let (scoring, exe) = match prepared {
            Ok(prepared) => prepared,
            Err(e) => {
                shadelab_grade::gradescope::write_failure(autograder, &e.to_string())?;
                return Err(e);
            }
        };
        let run = shadelab_grade::gradescope::Autograder {
            dir: autograder.clone(),
            child_args,
            timeout: Duration::from_secs(*timeout),
            tasks: scoring,
        };
        let results = shadelab_grade::gradescope::run(&exe, &run)?;
        println!("{}", results["output"].as_str().unwrap_or_default());
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(batch) = &args.batch {
        return run_batch(batch, &args);
    }
    if args.serve {
        return serve(&args);
    }
    let submission = Submission::open(args.submission.as_deref().expect("clap requires a submission"))?;
    let mut grader = grader(&args)?;
    let options = GradeOptions {
        hidden: !args.public,
        only: args.tasks.clone(),
        out: args.out.clone(),
        skip_hints: false,
        skip_combined: false,
    };
    let report = grader.grade(&submission, &options);
    print!("{}", report.table());
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&report)?;
        std::fs::write(path, json).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(if report.all_passed() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

/// Where the prebuilt grader `program` runs: the Ubuntu releases of Gradescope's images whose C
/// library is as new as the one it needs (setup.sh builds a grader on the others).
fn prebuilt_note(program: &std::path::Path) -> Result<String, Failure> {
    let bytes = std::fs::read(program).map_err(|e| format!("cannot read {}: {e}", program.display()))?;
    let ubuntu = [("18.04", (2, 27)), ("20.04", (2, 31)), ("22.04", (2, 35)), ("24.04", (2, 39))];
    Ok(match shadelab_grade::gradescope::glibc_needed(&bytes) {
        Some(needed @ (major, minor)) => {
            let runs: Vec<&str> =
                ubuntu.iter().filter(|(_, has)| *has >= needed).map(|(release, _)| *release).collect();
            format!(
                "the prebuilt grader needs glibc {major}.{minor}: it runs on Ubuntu {} (setup.sh builds one on older images)",
                if runs.is_empty() { "none of 18.04-24.04".to_owned() } else { runs.join(", ") }
            )
        }
        None => {
            "the prebuilt grader names no glibc version: setup.sh tries it, and builds one if it does not run".into()
        }
    })
}

/// `--serve`: one grader for every request on standard input. A request that cannot be
/// graded says why on standard error; every request ends with its done line there.
fn serve(args: &Args) -> Result<ExitCode, Failure> {
    let mut grader = grader(args)?;
    // For the tests of batch mode and the autograder: a child that dies on every request, as
    // one does when a driver's assertion fails, so that they can show what is reported then.
    let abort = std::env::var_os("SHADELAB_GRADE_TEST_ABORT").is_some();
    for line in std::io::stdin().lines() {
        let request: batch::Request = serde_json::from_str(&line?)?;
        if abort {
            std::process::abort();
        }
        let graded = (|| -> Result<(), Failure> {
            let submission = Submission::open(&request.submission)?;
            let options = GradeOptions {
                hidden: !args.public,
                only: args.tasks.clone(),
                out: Some(request.images.clone()),
                skip_hints: false,
                skip_combined: false,
            };
            let report = grader.grade(&submission, &options);
            let json = serde_json::to_string_pretty(&report)?;
            std::fs::write(&request.json, json).map_err(|e| format!("cannot write {}: {e}", request.json.display()))?;
            Ok(())
        })();
        if let Err(e) = graded {
            eprintln!("error: {e}");
        }
        eprintln!("{}", request.done_line());
    }
    Ok(ExitCode::SUCCESS)
}

/// The grader the arguments describe: its root, cache, reference backend and tasks.
fn grader(args: &Args) -> Result<Grader, Failure> {
    let root = args.root.clone().unwrap_or_else(workspace_root);
    let gpu = Gpu::headless()?;
    let keep =
        if args.submission.is_some() || args.one_submission { Keep::OneSubmission } else { Keep::EverySubmission };
    let mut grader = Grader::new(&gpu, &root)?.with_keep(keep);
    if let Some(cache) = &args.cache {
        grader = grader.with_cache_dir(cache.clone());
    }
    if let Some(name) = &args.reference_backend {
        let backends = wgpu::Backends::from_comma_list(name);
        if backends.is_empty() {
            return Err(format!("unknown backend `{name}` (known: vulkan, gl, metal, dx12)").into());
        }
        let reference = Gpu::on(backends).map_err(|e| format!("the reference backend: {e}"))?;
        grader = grader.with_reference_gpu(&reference);
    }
    let known: Vec<&str> = grader.tasks().iter().map(|t| t.task.id.as_str()).collect();
    if let Some(unknown) = args.tasks.iter().find(|t| !known.contains(&t.as_str())) {
        return Err(format!("unknown task `{unknown}` (known: {})", known.join(", ")).into());
    }
    Ok(grader)
}

/// How the tasks a run grades (`only`, or all) are scored, hidden views counted or not.
fn scoring(root: &std::path::Path, only: &[String], hidden: bool) -> Result<Vec<Scoring>, Failure> {
    // Numbered among all the tasks, so that a task keeps its number when others are left out.
    let tasks = shadelab_grade::manifest::load_tasks(&root.join("tasks"))?;
    if let Some(unknown) = only.iter().find(|id| !tasks.iter().any(|t| t.task.id == **id)) {
        let known: Vec<&str> = tasks.iter().map(|t| t.task.id.as_str()).collect();
        return Err(format!("unknown task `{unknown}` (known: {})", known.join(", ")).into());
    }
    Ok(Scoring::all(&tasks, hidden).into_iter().filter(|s| only.is_empty() || only.contains(&s.id)).collect())
}

fn run_batch(batch: &std::path::Path, args: &Args) -> Result<ExitCode, Failure> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?;
    let mut child_args = Vec::new();
    if args.public {
        child_args.push("--public".to_owned());
    }
    if !args.tasks.is_empty() {
        child_args.extend(["--tasks".to_owned(), args.tasks.join(",")]);
    }
    if let Some(root) = &args.root {
        child_args.extend(["--root".to_owned(), root.display().to_string()]);
    }
    if let Some(backend) = &args.reference_backend {
        child_args.extend(["--reference-backend".to_owned(), backend.clone()]);
    }
    let root = args.root.clone().unwrap_or_else(workspace_root);
    let tasks = scoring(&root, &args.tasks, !args.public)?;
    let options = BatchOptions {
        root: batch.to_owned(),
        out: args.out.clone().expect("clap requires --out with --batch"),
        jobs: args.jobs,
        timeout: Duration::from_secs(args.timeout),
        child_args,
        tasks,
        shard: args.shard,
    };
    let progress = ProgressBar::new(0).with_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} submissions, {elapsed} elapsed, ~{eta} left  {msg}")
            .expect("the template is valid"),
    );
    let results = batch::run(&exe, &options, &progress)?;
    progress.finish_and_clear();
    let mut all_passed = true;
    for r in &results {
        let line = match &r.outcome {
            Outcome::Graded(report) => {
                all_passed &= report.all_passed();
                let passed = report.tasks.iter().filter(|t| t.passed).count();
                format!("{passed}/{} tasks passed", report.tasks.len())
            }
            Outcome::Timeout => {
                all_passed = false;
                format!("timeout after {} s", args.timeout)
            }
            Outcome::Failed(why) => {
                all_passed = false;
                format!("error: {why}")
            }
        };
        println!("{:<30} {line}  ({:.1} s)", r.name, r.seconds);
    }
    println!("wrote {}", options.out.join("index.html").display());
    Ok(if all_passed { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}
