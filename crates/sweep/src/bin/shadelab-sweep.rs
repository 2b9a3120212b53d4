//! Measures error against run time and writes CSVs, PNG plots with their Pareto fronts and a
//! summary: shadow maps (size x filter x bias) against exact ray-cast visibility, texture
//! filtering and cube-map face sizes against supersampled references.

use clap::Parser;
use shadelab_render::{Gpu, workspace_root};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "shadelab-sweep",
    version,
    about = "Error against run time for shadow maps, texture filtering and cube maps",
    after_help = "Exit codes: 0 written, 1 a sweep failed, 2 usage error."
)]
struct Args {
    /// Where the CSVs, plots and summary go (the committed figures are in docs/sweeps: a run
    /// from a checkout that writes there replaces them).
    #[arg(long)]
    out: PathBuf,
    /// The checkout holding tasks/, solutions/ and assets/ (default: found automatically).
    #[arg(long)]
    root: Option<PathBuf>,
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    let root = args.root.clone().unwrap_or_else(workspace_root);
    let run = || -> Result<(), String> {
        let gpu = Gpu::headless().map_err(|e| e.to_string())?;
        let summary = shadelab_sweep::run(&gpu, &root, &args.out, |step| eprintln!("{step}"))?;
        print!("{summary}");
        println!("wrote {}", args.out.display());
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
