//! Writes every generated asset into `assets/` (or `--out DIR`), or checks that the files
//! there are up to date.

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    version,
    about = "Generate shadelab's meshes and images",
    after_help = "Exit codes: 0 written (with --check: up to date), 1 with --check: something differs, 2 a \
                  file cannot be written or usage error."
)]
struct Args {
    /// Folder to write into; defaults to the checkout's assets/.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Only compare the folder with what would be generated; exit 1 if anything differs.
    #[arg(long)]
    check: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let root = args.out.unwrap_or_else(shadelab_assets::default_assets_dir);
    let assets = shadelab_assets::all_assets();
    if args.check {
        let stale = shadelab_assets::check(&root, &assets);
        for s in &stale {
            match s {
                shadelab_assets::Stale::OutOfDate(path) => eprintln!("out of date: {}", path.display()),
                shadelab_assets::Stale::Extra(path) => eprintln!("not generated: {}", path.display()),
            }
        }
        return if stale.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE };
    }
    for asset in assets {
        let path = root.join(&asset.relative_path);
        let written =
            path.parent().map_or(Ok(()), std::fs::create_dir_all).and_then(|()| std::fs::write(&path, &asset.contents));
        match written {
            Ok(()) => println!("wrote {} ({} bytes)", path.display(), asset.contents.len()),
            Err(err) => {
                eprintln!("error: cannot write {}: {err}", path.display());
                return ExitCode::from(2);
            }
        }
    }
    ExitCode::SUCCESS
}
