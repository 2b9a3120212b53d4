//! Generates rewrites and mutations of every task's reference code, grades them, and prints
//! the valid pass rate, the detection rate and every survivor with its reason.
//!
//! Exit codes: 0 every rewrite passes and every task detects at least `--min-rate` of its
//! effective mutations, 1 otherwise, 2 usage or setup error.

use clap::Parser;
use shadelab_grade::Grader;
use shadelab_render::{Gpu, workspace_root};
use shadelab_variants::run::{self, Options};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "shadelab-variants",
    version,
    about = "Grade generated rewrites and mutations of the tasks' reference code",
    after_help = "Exit codes: 0 every rewrite passes and every task detects at least --min-rate of its \
                  effective mutations, 1 otherwise, 2 usage or setup error."
)]
struct Args {
    /// Only these task ids, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    tasks: Vec<String>,
    /// The seed of the rewrites and mutations made: the same seed, the same variants.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Rewrites per task, at least (every single rewrite is made, then pairs of them).
    #[arg(long, default_value_t = 20)]
    rewrites: usize,
    /// Grade only a seeded sample of this many rewrites and mutations per task.
    #[arg(long)]
    sample: Option<usize>,
    /// The least share of the effective mutations each task must detect.
    #[arg(long, default_value_t = 0.95)]
    min_rate: f64,
    /// Write every outcome as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// The checkout holding tasks/, solutions/ and assets/ (default: found automatically).
    #[arg(long)]
    root: Option<PathBuf>,
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("error")).init();
    let args = Args::parse();
    let root = args.root.clone().unwrap_or_else(workspace_root);
    let setup = || -> Result<_, String> {
        let gpu = Gpu::headless().map_err(|e| e.to_string())?;
        let grader = Grader::new(&gpu, &root).map_err(|e| e.to_string())?;
        Ok(grader)
    };
    let mut grader = match setup() {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let options = Options {
        tasks: args.tasks.clone(),
        seed: args.seed,
        rewrites: args.rewrites,
        sample: args.sample,
        scratch: std::env::temp_dir().join(format!("shadelab-variants-{}", std::process::id())),
    };
    let started = std::time::Instant::now();
    let figures = match run::run(&mut grader, &root, &options, &mut |line| eprintln!("{line}")) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    print!("{}", run::report(&figures));
    println!("\n{} tasks in {:.0} s on {}", figures.len(), started.elapsed().as_secs_f64(), grader_adapter(&grader));
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&figures).expect("figures serialise");
        if let Err(e) = std::fs::write(path, json) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    let good =
        figures.iter().all(|f| f.rewrites_passed() == f.rewrites_compiled() && f.detection_rate() >= args.min_rate);
    if good { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}

fn grader_adapter(grader: &Grader) -> String {
    grader.adapter_summary()
}
