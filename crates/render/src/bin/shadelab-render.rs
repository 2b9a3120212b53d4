//! Renders a lab scene headlessly to a PNG, or reports the shader diagnostics.
//!
//! Exit codes: 0 rendered, 1 the shaders have errors (printed as `path:line:col: error: ...`),
//! 2 usage or setup error (no GPU adapter, missing scene, unwritable output).

use clap::Parser;
use shadelab_render::plan::Plan;
use shadelab_render::texture::TextureData;
use shadelab_render::{Gpu, Msaa, RenderRequest, Renderer, Scene, View, workspace_root};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "shadelab-render", version, about = "Render a shadelab scene headlessly to a PNG")]
struct Args {
    /// Scene name under tasks/scenes/ (e.g. `shadow`) or a path to a scene JSON file.
    #[arg(long, default_value = "shadow")]
    scene: String,
    /// Folder laid out like shaders/: the handout (`shaders`), the reference (`solutions`) or a
    /// student's copy.
    #[arg(long, default_value = "shaders")]
    shaders: PathBuf,
    /// Seconds since the start of the animation.
    #[arg(long, default_value_t = 0.0)]
    time: f64,
    #[arg(long, default_value_t = 800)]
    width: u32,
    #[arg(long, default_value_t = 600)]
    height: u32,
    /// Samples per pixel: 1 (off) or 4. Defaults to the scene's setting.
    #[arg(long)]
    msaa: Option<u32>,
    /// What to draw.
    #[arg(long, value_enum, default_value_t = View::Final)]
    view: View,
    /// Switch the extra task's 3x3 PCF on or off (default: the scene's setting).
    #[arg(long)]
    pcf: Option<bool>,
    /// Mipmapping of the lab's texture, on (trilinear) or off (level 0, linear); default: the
    /// scene's.
    #[arg(long)]
    mipmaps: Option<bool>,
    /// Maximum anisotropy 1..=16 (needs --mipmaps true); default: the scene's.
    #[arg(long)]
    anisotropy: Option<u16>,
    /// Colour each mip level (texture-filtering scene) to show which level is read.
    #[arg(long)]
    mip_debug: bool,
    /// Folder with the generated meshes and textures.
    #[arg(long)]
    assets: Option<PathBuf>,
    /// Print the passes and textures the render needs (with their sizes in bytes) and exit.
    #[arg(long)]
    plan: bool,
    /// Output PNG.
    #[arg(long, short, default_value = "out.png")]
    out: PathBuf,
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

fn run(args: Args) -> Result<ExitCode, String> {
    let root = workspace_root();
    let scene_path = if args.scene.ends_with(".json") {
        PathBuf::from(&args.scene)
    } else {
        root.join("tasks/scenes").join(format!("{}.json", args.scene))
    };
    let scene = Scene::load(&scene_path).map_err(|e| e.to_string())?;
    let mut request = RenderRequest::new(&scene, args.width, args.height, args.time);
    if let Some(n) = args.msaa {
        request.msaa = Msaa::try_from(n)?;
    }
    request.view = args.view;
    request.pcf = args.pcf;
    request.mip_debug = args.mip_debug;
    let scene_sampling = scene.texture.as_ref().map(|t| t.sampling).unwrap_or_default();
    if args.mipmaps.is_some() || args.anisotropy.is_some() {
        let sampling = shadelab_render::scene::Sampling {
            mipmaps: args.mipmaps.unwrap_or(scene_sampling.mipmaps),
            anisotropy: args.anisotropy.unwrap_or(scene_sampling.anisotropy),
        };
        sampling.validate().map_err(|e| e.to_string())?;
        request.sampling = Some(sampling);
    }
    let assets = args.assets.unwrap_or_else(|| root.join("assets"));
    if args.plan {
        let texture_size = match &scene.texture {
            Some(t) => Some(TextureData::load(&assets, &t.source).map_err(|e| e.to_string())?.size),
            None => None,
        };
        print!("{}", Plan::new(&scene, &request, request.sampling.unwrap_or(scene_sampling), texture_size));
        return Ok(ExitCode::SUCCESS);
    }
    let gpu = Gpu::headless().map_err(|e| e.to_string())?;
    let mut renderer = Renderer::new(&gpu, scene, &assets).map_err(|e| e.to_string())?;
    if let Err(diagnostics) = renderer.load_shaders(&args.shaders) {
        for d in &diagnostics {
            eprintln!("{d}");
        }
        eprintln!();
        for d in &diagnostics {
            eprintln!("{}", d.rendered);
        }
        return Ok(ExitCode::FAILURE);
    }
    let frame = renderer.render(&request).map_err(|e| e.to_string())?;
    let mut image = frame.image;
    if args.view == View::Direction {
        // Directions run from -1 to 1: shown as colours from 0 to 1.
        image.pixels.iter_mut().for_each(|p| *p = [p[0] * 0.5 + 0.5, p[1] * 0.5 + 0.5, p[2] * 0.5 + 0.5, 1.0]);
    }
    image.save_png(&args.out).map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    let gpu_time = frame.timings.gpu.map(|t| format!(", {:.2} ms by the GPU's clock", t.as_secs_f64() * 1e3));
    println!(
        "wrote {} ({}x{}, t = {} s, {} ms{} on {})",
        args.out.display(),
        args.width,
        args.height,
        args.time,
        frame.timings.render.as_millis(),
        gpu_time.unwrap_or_default(),
        gpu.summary()
    );
    Ok(ExitCode::SUCCESS)
}
