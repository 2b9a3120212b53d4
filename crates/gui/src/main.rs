//! `shadelab`: opens the workbench (by default on the shadow lab with the handout shaders).

use clap::Parser;
use shadelab::{CompareMode, Options, Workbench};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "shadelab",
    version,
    about = "The shadelab workbench: edit the lab's WGSL, see it live",
    after_help = "Exit codes: 0 the window was closed, 2 usage error or the workbench could not start \
                  (no display, no graphics adapter, no lab files)."
)]
struct Args {
    /// The task to open, e.g. shadow-2.4 (default: the first shadow-lab task).
    #[arg(long)]
    task: Option<String>,
    /// The folder with your shaders, laid out like shaders/.
    #[arg(long, default_value = "shaders")]
    shaders: PathBuf,
    /// The view to start with.
    #[arg(long, value_enum, default_value_t = Compare::SideBySide)]
    compare: Compare,
    /// The checkout holding tasks/, solutions/ and assets/ (default: found automatically).
    #[arg(long)]
    root: Option<PathBuf>,
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = Args::parse();
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"].iter().any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    if !has_display {
        eprintln!(
            "error: no display (neither DISPLAY nor WAYLAND_DISPLAY is set).\n\
             Without one, render headlessly:  cargo run --release -p shadelab-render -- --help\n\
             or check your shaders:           cargo run --release -p shadelab-grade -- shaders --public\n\
             (or run the workbench under Xvfb: xvfb-run -a cargo run --release)"
        );
        return ExitCode::from(2);
    }
    let root = args.root.unwrap_or_else(shadelab_render::workspace_root);
    let shaders = if args.shaders.is_absolute() {
        args.shaders
    } else {
        std::env::current_dir().map(|d| d.join(&args.shaders)).unwrap_or(args.shaders)
    };
    let compare = match args.compare {
        Compare::Yours => CompareMode::Student,
        Compare::Reference => CompareMode::Reference,
        Compare::SideBySide => CompareMode::SideBySide,
        Compare::Wipe => CompareMode::Wipe,
        Compare::Difference => CompareMode::Difference,
    };
    let options = Options { root, shaders, task: args.task, compare, watchdog: shadelab::WATCHDOG };
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_title("shadelab"),
        ..Default::default()
    };
    let result = eframe::run_native(
        "shadelab",
        native,
        Box::new(move |cc| Ok(Box::new(App(Workbench::new(&cc.egui_ctx, options)?)) as Box<dyn eframe::App>)),
    );
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Compare {
    Yours,
    Reference,
    SideBySide,
    Wipe,
    Difference,
}

struct App(Workbench);

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.0.ui(ui);
    }
}
