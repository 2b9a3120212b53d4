//! Grades a submission (a folder laid out like `shaders/`) against the reference.
//!
//! Exit codes: 0 every task passes, 1 some task fails, 2 usage or setup error.

use clap::Parser;
use shadelab_grade::{GradeOptions, Grader, Submission};
use shadelab_render::{Gpu, workspace_root};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "shadelab-grade", about = "Grade shadelab submissions against the reference")]
struct Args {
    /// The submission: a folder laid out like shaders/ (shadow/light.wgsl, shadow/shadow.wgsl,
    /// envmap/envmap.wgsl).
    submission: PathBuf,
    /// Only these task ids, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    tasks: Vec<String>,
    /// Grade the public views only (what students may run).
    #[arg(long)]
    public: bool,
    /// Write the report as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write student, reference and difference PNGs for every view under this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The checkout holding tasks/, solutions/ and assets/ (default: found automatically).
    #[arg(long)]
    root: Option<PathBuf>,
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    match run(Args::parse()) {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn run(args: Args) -> Result<ExitCode, String> {
    let root = args.root.unwrap_or_else(workspace_root);
    let submission = Submission::open(&args.submission)?;
    let gpu = Gpu::headless().map_err(|e| e.to_string())?;
    let mut grader = Grader::new(&gpu, &root).map_err(|e| e.to_string())?;
    let known: Vec<&str> = grader.tasks().iter().map(|t| t.task.id.as_str()).collect();
    if let Some(unknown) = args.tasks.iter().find(|t| !known.contains(&t.as_str())) {
        return Err(format!("unknown task `{unknown}` (known: {})", known.join(", ")));
    }
    let options = GradeOptions { hidden: !args.public, only: args.tasks, out: args.out };
    let report = grader.grade(&submission, &options);
    print!("{}", report.table());
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        std::fs::write(path, json).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(if report.all_passed() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}
