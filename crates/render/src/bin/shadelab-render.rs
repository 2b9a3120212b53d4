//! Renders a lab scene headlessly to a PNG, or reports the shader diagnostics; `--check`
//! only compiles every lab's files (what an editor's build task runs).
//!
//! Exit codes: 0 rendered (or checked), 1 the shaders have errors (printed as
//! `path:line:col: error: ...`), 2 usage or setup error (no GPU adapter, missing scene,
//! unwritable output).

use clap::Parser;
use shadelab_render::plan::Plan;
use shadelab_render::shader::Diagnostic;
use shadelab_render::texture::TextureData;
use shadelab_render::{Gpu, Lab, Msaa, RenderRequest, Renderer, Scene, View, workspace_root};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "shadelab-render",
    version,
    about = "Render a shadelab scene headlessly to a PNG",
    after_help = "Exit codes: 0 rendered (or checked), 1 the shaders have errors (printed as \
                  path:line:col: error: ...), 2 usage or setup error (no GPU adapter, missing scene, \
                  unwritable output)."
)]
struct Args {
    /// Scene name under tasks/scenes/ (e.g. `shadow`) or a path to a scene JSON file.
    /// Default: `shadow`; with `--check`, every lab.
    #[arg(long)]
    scene: Option<String>,
    /// Folder laid out like shaders/: the handout (`shaders`), the reference (`solutions`) or a
    /// student's copy.
    #[arg(long, default_value = "shaders")]
    shaders: PathBuf,
    /// Seconds since the start of the animation.
    #[arg(long, default_value_t = 0.0)]
    time: f64,
    /// The picture's width in pixels.
    #[arg(long, default_value_t = 800)]
    width: u32,
    /// The picture's height in pixels.
    #[arg(long, default_value_t = 600)]
    height: u32,
    /// Samples per pixel: 1 (off) or 4. Defaults to the scene's setting.
    #[arg(long)]
    msaa: Option<u32>,
    /// What to draw.
    #[arg(long, value_enum, default_value_t = View::Final)]
    view: View,
    /// Switch the extra task's 3x3 PCF on (default: the scene's setting).
    #[arg(long, overrides_with = "no_pcf")]
    pcf: bool,
    /// Switch the extra task's 3x3 PCF off.
    #[arg(long)]
    no_pcf: bool,
    /// Mipmap the lab's texture: trilinear filtering (default: the scene's setting).
    #[arg(long, overrides_with = "no_mipmaps")]
    mipmaps: bool,
    /// Sample the lab's texture's level 0 alone, linearly.
    #[arg(long)]
    no_mipmaps: bool,
    /// Maximum anisotropy 1..=16 (needs mipmaps); default: the scene's.
    #[arg(long)]
    anisotropy: Option<u16>,
    /// Colour each mip level (texture-filtering scene) to show which level is read.
    #[arg(long)]
    mip_debug: bool,
    /// Folder with the generated meshes and textures (default: the root's `assets/`).
    #[arg(long)]
    assets: Option<PathBuf>,
    /// The checkout or student bundle whose tasks/scenes and assets to use (default: the
    /// current folder when it is one, else the checkout this was built from).
    #[arg(long)]
    root: Option<PathBuf>,
    /// Compile the shaders of every lab found in `--shaders` (or the scene's lab) on the GPU,
    /// print their errors and render nothing.
    #[arg(long, conflicts_with_all = ["plan", "png"])]
    check: bool,
    /// Print the passes and textures the render needs (with their sizes in bytes) and exit.
    #[arg(long)]
    plan: bool,
    /// The PNG to write.
    #[arg(long, default_value = "out.png")]
    png: PathBuf,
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

/// A setting a pair of switches (`--x`, `--no-x`; the last given wins) overrides, if either
/// was given.
fn switch(on: bool, off: bool) -> Option<bool> {
    (on || off).then_some(on)
}

/// The scene a `--scene` argument names: a JSON file, or a name under the root's tasks/scenes.
fn scene_path(root: &Path, scene: &str) -> PathBuf {
    if scene.ends_with(".json") {
        PathBuf::from(scene)
    } else {
        root.join("tasks/scenes").join(format!("{scene}.json"))
    }
}

/// Prints diagnostics as editors read them (one `path:line:col: error:` line each), then
/// with their excerpts.
fn print_diagnostics(diagnostics: &[Diagnostic]) {
    for d in diagnostics {
        eprintln!("{d}");
    }
    eprintln!();
    for d in diagnostics {
        eprintln!("{}", d.rendered);
    }
}

fn run(args: Args) -> Result<ExitCode, String> {
    let root = args.root.clone().unwrap_or_else(workspace_root);
    let assets = args.assets.clone().unwrap_or_else(|| root.join("assets"));
    if args.check {
        return check(&args, &root, &assets);
    }
    let scene =
        Scene::load(&scene_path(&root, args.scene.as_deref().unwrap_or("shadow"))).map_err(|e| e.to_string())?;
    let mut request = RenderRequest::new(&scene, args.width, args.height, args.time);
    if let Some(n) = args.msaa {
        request.msaa = Msaa::try_from(n)?;
    }
    request.view = args.view;
    request.pcf = switch(args.pcf, args.no_pcf);
    request.mip_debug = args.mip_debug;
    let scene_sampling = scene.texture.as_ref().map(|t| t.sampling).unwrap_or_default();
    let mipmaps = switch(args.mipmaps, args.no_mipmaps);
    if mipmaps.is_some() || args.anisotropy.is_some() {
        let sampling = shadelab_render::scene::Sampling {
            mipmaps: mipmaps.unwrap_or(scene_sampling.mipmaps),
            anisotropy: args.anisotropy.unwrap_or(scene_sampling.anisotropy),
        };
        sampling.validate().map_err(|e| e.to_string())?;
        request.sampling = Some(sampling);
    }
    if args.plan {
        let texture_size = match &scene.texture {
            Some(t) => Some(TextureData::load(&assets, &t.source).map_err(|e| e.to_string())?.size),
            None => None,
        };
        print!(
            "{}",
            Plan::new(&scene, &request, request.sampling.unwrap_or(scene_sampling), texture_size, Default::default())
        );
        return Ok(ExitCode::SUCCESS);
    }
    let gpu = Gpu::headless().map_err(|e| e.to_string())?;
    let mut renderer = Renderer::new(&gpu, scene, &assets).map_err(|e| e.to_string())?;
    if let Err(diagnostics) = renderer.load_shaders(&args.shaders) {
        print_diagnostics(&diagnostics);
        return Ok(ExitCode::FAILURE);
    }
    let frame = renderer.render(&request).map_err(|e| e.to_string())?;
    let mut image = frame.image;
    if args.view == View::Direction {
        // Directions run from -1 to 1: shown as colours from 0 to 1.
        image.pixels.iter_mut().for_each(|p| *p = [p[0] * 0.5 + 0.5, p[1] * 0.5 + 0.5, p[2] * 0.5 + 0.5, 1.0]);
    }
    image.save_png(&args.png).map_err(|e| format!("cannot write {}: {e}", args.png.display()))?;
    let gpu_time = frame.timings.gpu.map(|t| format!(", {:.2} ms by the GPU's clock", t.as_secs_f64() * 1e3));
    println!(
        "wrote {} ({}x{}, t = {} s, {} ms{} on {})",
        args.png.display(),
        args.width,
        args.height,
        args.time,
        frame.timings.render.as_millis(),
        gpu_time.unwrap_or_default(),
        gpu.summary()
    );
    Ok(ExitCode::SUCCESS)
}

/// `--check`: every lab with a folder in `--shaders` (or the scene's lab) compiled for its
/// scene, as the workbench and the grader compile it.
fn check(args: &Args, root: &Path, assets: &Path) -> Result<ExitCode, String> {
    let scenes: Vec<PathBuf> = match &args.scene {
        Some(scene) => vec![scene_path(root, scene)],
        None => Lab::ALL
            .iter()
            .filter(|lab| !lab.files().is_empty() && args.shaders.join(lab.name()).is_dir())
            .map(|lab| scene_path(root, lab.spec().scene))
            .collect(),
    };
    if scenes.is_empty() {
        return Err(format!("no lab folder ({}) in {}", lab_names().join(", "), args.shaders.display()));
    }
    let gpu = Gpu::headless().map_err(|e| e.to_string())?;
    let mut checked = Vec::new();
    let mut errors = Vec::new();
    for path in scenes {
        let scene = Scene::load(&path).map_err(|e| e.to_string())?;
        let mut renderer = Renderer::new(&gpu, scene, assets).map_err(|e| e.to_string())?;
        match renderer.load_shaders(&args.shaders) {
            Ok(()) => checked.push(renderer.lab().name()),
            Err(d) => errors.extend(d),
        }
    }
    if !errors.is_empty() {
        print_diagnostics(&errors);
        return Ok(ExitCode::FAILURE);
    }
    println!("no errors in {} ({})", args.shaders.display(), checked.join(", "));
    Ok(ExitCode::SUCCESS)
}

fn lab_names() -> Vec<&'static str> {
    Lab::ALL.iter().filter(|lab| !lab.files().is_empty()).map(|lab| lab.name()).collect()
}
