//! Which depth bias separates shadow acne from peter-panning with a Depth32Float map.
//!
//! `cargo bench -p shadelab-render --bench shadow_bias [-- --csv FILE]`. For each bias the
//! shadow term (hard compare, no MSAA) of the reference shaders is compared with a render whose
//! map is 8x finer (8192²) and whose bias is tiny (1e-4): its texels are so small that its
//! own slope error stays below the difference anything visible makes. Pixels shadowed here but
//! lit there are false shadow (acne); lit here but shadowed there are missing shadow
//! (peter-panning, or light leaking under the feet). The last column is the mean absolute
//! luminance difference of the final images: how much of either error one can see (errors on
//! the terminator, where the diffuse term is near zero, barely show). Three light positions.

use shadelab_render::{Gpu, Msaa, RenderRequest, Renderer, Scene, View, workspace_root};
use std::fmt::Write;

const BIASES: [f64; 9] = [0.0, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 3e-3, 5e-3, 1e-2];
const TIMES: [f64; 3] = [0.5, 2.0, 3.6];
const SIZE: (u32, u32) = (800, 600);

/// The shadow term and the final image's luminance.
fn render(gpu: &Gpu, scene: &Scene, map_size: u32, bias: f64, time: f64) -> (Vec<f32>, Vec<f32>) {
    let root = workspace_root();
    let mut scene = scene.clone();
    let shadow = scene.light.as_mut().and_then(|l| l.shadow.as_mut()).unwrap();
    shadow.map_size = map_size;
    shadow.bias = bias;
    let mut renderer = Renderer::new(gpu, scene.clone(), &root.join("assets")).unwrap();
    renderer.load_shaders(&root.join("solutions")).unwrap();
    let mut request = RenderRequest::new(&scene, SIZE.0, SIZE.1, time);
    request.msaa = Msaa::Off;
    request.pcf = Some(false);
    let image = renderer.render(&request).unwrap().image;
    let luminance = image.pixels.iter().map(|p| (p[0] + p[1] + p[2]) / 3.0).collect();
    request.view = View::ShadowTerm;
    let term = renderer.render(&request).unwrap().image.pixels.iter().map(|p| p[0]).collect();
    (term, luminance)
}

fn main() {
    let csv_path = std::env::args().skip_while(|a| a != "--csv").nth(1);
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    let scene = Scene::load(&workspace_root().join("tasks/scenes/shadow.json")).unwrap();
    let map_size = scene.shadow().unwrap().map_size;
    println!("adapter: {}", gpu.summary());
    println!("shadow map {map_size}² vs 8192² reference, {}x{} px, t = {TIMES:?} s", SIZE.0, SIZE.1);
    println!(
        "{:>8} {:>14} {:>16} {:>14} {:>22}",
        "bias", "false shadow", "missing shadow", "% of geometry", "image error (x1e-4)"
    );
    let references: Vec<_> = TIMES.iter().map(|&t| render(&gpu, &scene, 8192, 1e-4, t)).collect();
    let mut csv = String::from("bias,false_shadow_px,missing_shadow_px,geometry_px,mean_abs_luminance_error\n");
    for bias in BIASES {
        let (mut false_shadow, mut missing, mut geometry, mut error) = (0usize, 0usize, 0usize, 0.0f64);
        for (&time, (ref_term, ref_image)) in TIMES.iter().zip(&references) {
            let (term, image) = render(&gpu, &scene, map_size, bias, time);
            for (&t, &r) in term.iter().zip(ref_term) {
                if r == 0.0 || r == 1.0 {
                    geometry += 1;
                }
                false_shadow += usize::from(t == 0.0 && r == 1.0);
                missing += usize::from(t == 1.0 && r == 0.0);
            }
            error += image.iter().zip(ref_image).map(|(a, b)| f64::from((a - b).abs())).sum::<f64>();
        }
        let share = 100.0 * (false_shadow + missing) as f64 / geometry as f64;
        let error = error / (TIMES.len() * (SIZE.0 * SIZE.1) as usize) as f64;
        println!("{bias:>8} {false_shadow:>14} {missing:>16} {share:>13.3}% {:>22.3}", error * 1e4);
        writeln!(csv, "{bias},{false_shadow},{missing},{geometry},{error:.8}").unwrap();
    }
    if let Some(path) = csv_path {
        std::fs::write(&path, csv).unwrap();
        println!("wrote {path}");
    }
}
