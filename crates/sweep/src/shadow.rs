//! Shadow-map error against run time, measured against exact visibility.
//!
//! Ground truth per frame: every pixel's world position comes from the camera's depth buffer
//! of the same render (unprojected in f64), and a ray from it to the light is cast against the
//! casters' triangles ([`Bvh`]). Each configuration (map size × filter × bias) is rendered
//! with the reference shaders, the filter's kernel put in by the renderer, and compared
//! pixel by pixel: its shadow term against the exact visibility on the surfaces facing the
//! light, and its final image (FLIP) against the final image with exact visibility, composed
//! from the scene drawn fully lit and drawn with ambient light only.

use super::raycast::Bvh;
use glam::{DMat4, DVec3, DVec4};
use shadelab_grade::metric;
use shadelab_render::assets::Assets;
use shadelab_render::mesh::MeshData;
use shadelab_render::scene::FrameState;
use shadelab_render::shader::ShaderSet;
use shadelab_render::{FloatImage, Gpu, Msaa, PcfKernel, RenderRequest, Renderer, Scene, View};
use std::path::Path;

pub const MAP_SIZES: [u32; 5] = [256, 512, 1024, 2048, 4096];
pub const BIASES: [f64; 3] = [0.0005, 0.001, 0.003];
/// Light positions along the orbit (seconds).
pub const TIMES: [f64; 3] = [0.5, 2.0, 3.6];
const SIZE: (u32, u32) = (400, 300);
/// Frames timed per configuration and light position (the median counts).
const TIMED: usize = 7;
/// Hits closer than this to the surface point are the surface itself (world units; the
/// figure is 3.9 tall, a depth-buffer step at the camera's distance is under 1e-3).
const SELF_HIT: f64 = 0.01;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    Hard,
    Hardware2x2,
    Pcf3x3,
    Pcf5x5,
    Poisson16,
}

impl Filter {
    pub const ALL: [Filter; 5] = [Filter::Hard, Filter::Hardware2x2, Filter::Pcf3x3, Filter::Pcf5x5, Filter::Poisson16];

    pub fn name(self) -> &'static str {
        match self {
            Filter::Hard => "hard compare",
            Filter::Hardware2x2 => "2x2 hardware PCF",
            Filter::Pcf3x3 => "3x3 PCF",
            Filter::Pcf5x5 => "5x5 PCF",
            Filter::Poisson16 => "Poisson 16",
        }
    }

    /// Shadow-map fetches per shaded pixel.
    pub fn taps(self) -> u32 {
        match self {
            Filter::Hard => 1,
            Filter::Hardware2x2 => 4,
            Filter::Pcf3x3 => 9,
            Filter::Pcf5x5 => 25,
            Filter::Poisson16 => 16,
        }
    }

    /// The kernel PCF runs for it (`None`: PCF off), put into the reference by the renderer.
    fn kernel(self) -> Option<PcfKernel> {
        match self {
            Filter::Hard => None,
            Filter::Hardware2x2 => Some(PcfKernel::Hardware2x2),
            Filter::Pcf3x3 => Some(PcfKernel::Pcf3x3),
            Filter::Pcf5x5 => Some(PcfKernel::Pcf5x5),
            Filter::Poisson16 => Some(PcfKernel::Poisson16),
        }
    }
}

/// A shadow-map configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    pub map_size: u32,
    pub filter: Filter,
    pub bias: f64,
}

/// Every map size × filter × bias of the sweep.
pub fn all_configs() -> Vec<Config> {
    let mut configs = Vec::new();
    for filter in Filter::ALL {
        for map_size in MAP_SIZES {
            for bias in BIASES {
                configs.push(Config { map_size, filter, bias });
            }
        }
    }
    configs
}

/// One configuration's figures over all light positions.
#[derive(Clone, Debug)]
pub struct Row {
    pub map_size: u32,
    pub filter: Filter,
    pub bias: f64,
    /// Pixels judged: surfaces facing the light, over all light positions.
    pub pixels: usize,
    /// Shadowed here, lit in truth (acne).
    pub false_shadow: usize,
    /// Lit here, shadowed in truth (peter-panning, light leaks).
    pub missing_shadow: usize,
    pub visibility_rmse: f64,
    pub flip_mean: f64,
    pub millis: f64,
}

impl Row {
    pub fn misclassified(&self) -> f64 {
        (self.false_shadow + self.missing_shadow) as f64 / self.pixels.max(1) as f64
    }

    pub const CSV_HEADER: &str = "map_size,filter,bias,taps_per_pixel,pixels,false_shadow_px,missing_shadow_px,misclassified_fraction,visibility_rmse,flip_mean,median_render_ms";

    pub fn csv(&self) -> String {
        format!(
            "{},{},{},{},{},{},{},{:.5},{:.5},{:.5},{:.3}",
            self.map_size,
            self.filter.name(),
            self.bias,
            self.filter.taps(),
            self.pixels,
            self.false_shadow,
            self.missing_shadow,
            self.misclassified(),
            self.visibility_rmse,
            self.flip_mean,
            self.millis
        )
    }
}

/// Exact visibility of each pixel of a picture.
#[derive(Clone, Debug)]
pub struct Visibility {
    /// Each pixel's world position (from the camera's depth); `None` for the background.
    pub world: Vec<Option<DVec3>>,
    /// Exact visibility per pixel; `None` for the background.
    pub visible: Vec<Option<bool>>,
    /// Pixels whose shadow term is judged: geometry facing the light.
    pub judged: Vec<bool>,
}

/// Exact visibility at one light position, and the reference's render of it.
pub struct Truth {
    pub time: f64,
    pub visibility: Visibility,
    /// The reference's shadow term.
    pub term: FloatImage,
    /// The final image with exact visibility.
    pub final_image: image::RgbaImage,
}

/// A shadow term against exact visibility, over the judged pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Classified {
    /// Pixels judged: surfaces facing the light.
    pub pixels: usize,
    /// Shadowed in the term, lit in truth (acne).
    pub false_shadow: usize,
    /// Lit in the term, shadowed in truth (peter-panning, light leaks).
    pub missing_shadow: usize,
    /// The sum of squared visibility errors.
    pub squared: f64,
}

impl Classified {
    pub fn rmse(&self) -> f64 {
        (self.squared / self.pixels.max(1) as f64).sqrt()
    }
}

/// One pixel of a shadow term against the exact visibility.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pixel {
    /// Background, or a surface facing away from the light.
    NotJudged,
    /// Judged: what the term says wrongly, if anything, and its squared visibility error.
    Judged(Option<Wrong>, f64),
}

/// What a judged pixel says wrongly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrong {
    /// Shadowed, lit in truth (acne).
    FalseShadow,
    /// Lit, shadowed in truth.
    MissingShadow,
}

impl Visibility {
    /// Each pixel of `term` against the exact visibility, in order (`term` is a shadow-term
    /// picture of the same request: its red channel the coefficient, 0 shadowed, 1 lit; under
    /// 0.5 counts as shadowed).
    pub fn pixels<'a>(&'a self, term: &'a FloatImage) -> impl Iterator<Item = Pixel> + 'a {
        term.pixels.iter().zip(&self.visible).zip(&self.judged).map(|((p, v), judged)| {
            let (Some(v), true) = (v, judged) else { return Pixel::NotJudged };
            let (ours, exact) = (f64::from(p[0]).clamp(0.0, 1.0), if *v { 1.0 } else { 0.0 });
            let wrong = match (ours < 0.5, *v) {
                (true, true) => Some(Wrong::FalseShadow),
                (false, false) => Some(Wrong::MissingShadow),
                _ => None,
            };
            Pixel::Judged(wrong, (ours - exact).powi(2))
        })
    }

    /// The judged pixels of `term` counted.
    pub fn classify(&self, term: &FloatImage) -> Classified {
        let mut c = Classified::default();
        for pixel in self.pixels(term) {
            let Pixel::Judged(wrong, squared) = pixel else { continue };
            c.pixels += 1;
            c.squared += squared;
            match wrong {
                Some(Wrong::FalseShadow) => c.false_shadow += 1,
                Some(Wrong::MissingShadow) => c.missing_shadow += 1,
                None => {}
            }
        }
        c
    }
}

/// Of the judged pixels of `term`, how many are wrong against `truth` and how.
pub fn classify(truth: &Truth, term: &FloatImage) -> Classified {
    truth.visibility.classify(term)
}

/// The picture size of the sweep and of [`truth`].
pub const PICTURE: (u32, u32) = SIZE;

fn request(scene: &Scene, time: f64, view: View) -> RenderRequest {
    let mut r = RenderRequest::new(scene, SIZE.0, SIZE.1, time);
    r.msaa = Msaa::Off;
    r.view = view;
    r
}

fn renderer(gpu: &Gpu, scene: Scene, root: &Path, set: &ShaderSet) -> Result<Renderer, String> {
    let mut r = Renderer::new(gpu, scene, &root.join("assets")).map_err(|e| e.to_string())?;
    r.set_shaders(set).map_err(|d| d.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))?;
    Ok(r)
}

fn render(r: &mut Renderer, request: &RenderRequest) -> Result<shadelab_render::Frame, String> {
    r.render(request).map_err(|e| e.to_string())
}

/// The casters' triangles at `state`, in world space, their meshes read from `assets`.
fn casters(scene_state: &FrameState, assets: &(impl Assets + ?Sized)) -> Result<Vec<[DVec3; 3]>, String> {
    let mut triangles = Vec::new();
    for object in scene_state.objects.iter().filter(|o| o.casts_shadow) {
        let mesh = MeshData::load(assets, &object.mesh).map_err(|e| e.to_string())?;
        let world =
            |i: u32| object.model.transform_point3(DVec3::from(mesh.vertices[i as usize].position.map(f64::from)));
        for t in mesh.indices.chunks_exact(3) {
            triangles.push([world(t[0]), world(t[1]), world(t[2])]);
        }
    }
    Ok(triangles)
}

/// The exact visibility of every pixel of `request`'s picture of `scene` (its camera, time,
/// size and parameters; no crop): each pixel's world position from `depth`, the camera's depth
/// buffer of that picture, unprojected in f64, and a ray from it to the light cast against the
/// casters' triangles (meshes read from `assets`). A pixel is judged where `term`, the
/// reference's shadow term of the same picture, does not mark the surface as facing away.
pub fn visibility(
    assets: &(impl Assets + ?Sized),
    scene: &Scene,
    request: &RenderRequest,
    depth: &[f32],
    term: &FloatImage,
) -> Result<Visibility, String> {
    let mut casting = Casting::new(assets, scene, request, depth.to_vec(), term)?;
    casting.cast(usize::MAX);
    Ok(casting.finish())
}

/// [`visibility`] a few pixels at a time, for a caller that must not wait for all of them (a
/// page, whose one thread also draws the frames).
pub struct Casting {
    width: u32,
    height: u32,
    depth: Vec<f32>,
    bvh: Bvh,
    inverse: DMat4,
    light: DVec3,
    visibility: Visibility,
}

impl Casting {
    /// The rays of `request`'s picture ready to be cast (see [`visibility`]): the casters'
    /// triangles sorted into their hierarchy, each pixel judged or not from `term`.
    pub fn new(
        assets: &(impl Assets + ?Sized),
        scene: &Scene,
        request: &RenderRequest,
        depth: Vec<f32>,
        term: &FloatImage,
    ) -> Result<Casting, String> {
        let (width, height) = (request.width, request.height);
        if request.crop.is_some() || depth.len() != (width * height) as usize || term.pixels.len() != depth.len() {
            return Err("the depth and the shadow term must be of the whole picture".into());
        }
        let scene = request.tuning.applied(scene);
        let camera = request.camera.as_ref().unwrap_or(&scene.camera);
        let aspect = f64::from(width) / f64::from(height);
        let state = FrameState::with_camera(&scene, camera, request.time, aspect).map_err(|e| e.to_string())?;
        let light = state.light.as_ref().ok_or("the scene has no light")?.position;
        let bvh = Bvh::new(casters(&state, assets)?);
        let inverse: DMat4 = (state.projection * state.view).inverse();
        let dont_care = shadelab_render::SHADOW_TERM_DONT_CARE;
        let judged = (depth.iter().zip(&term.pixels))
            .map(|(&d, p)| d < 1.0 && !(0..3).all(|c| (p[c] - dont_care[c]).abs() < 1e-3))
            .collect();
        let n = depth.len();
        let visibility = Visibility { world: Vec::with_capacity(n), visible: Vec::with_capacity(n), judged };
        Ok(Casting { width, height, depth, bvh, inverse, light, visibility })
    }

    /// Casts the rays of the next `pixels` pixels (the background's cost nothing); whether
    /// every pixel's is cast.
    pub fn cast(&mut self, pixels: usize) -> bool {
        let (width, height) = (f64::from(self.width), f64::from(self.height));
        let from = self.visibility.visible.len();
        let to = from.saturating_add(pixels).min(self.depth.len());
        for (i, &d) in self.depth.iter().enumerate().take(to).skip(from) {
            if d >= 1.0 {
                self.visibility.visible.push(None);
                self.visibility.world.push(None);
                continue;
            }
            let (x, y) = ((i as u32 % self.width) as f64 + 0.5, (i as u32 / self.width) as f64 + 0.5);
            let ndc = DVec4::new(x / width * 2.0 - 1.0, 1.0 - y / height * 2.0, f64::from(d), 1.0);
            let point = self.inverse * ndc;
            let point = point.truncate() / point.w;
            self.visibility.world.push(Some(point));
            self.visibility.visible.push(Some(!self.bvh.occluded(point, self.light, SELF_HIT)));
        }
        self.done()
    }

    /// Whether every pixel's ray is cast.
    pub fn done(&self) -> bool {
        self.visibility.visible.len() == self.depth.len()
    }

    /// The visibility, once [`Casting::done`] (before, the pixels not cast are background).
    pub fn finish(mut self) -> Visibility {
        let n = self.depth.len();
        self.visibility.visible.resize(n, None);
        self.visibility.world.resize(n, None);
        self.visibility
    }
}

/// Renders `scene` with `reference` at `time` and casts a ray from every pixel to the light.
pub fn truth(gpu: &Gpu, root: &Path, scene: &Scene, reference: &ShaderSet, time: f64) -> Result<Truth, String> {
    let mut base = renderer(gpu, scene.clone(), root, reference)?;
    let mut term_request = request(scene, time, View::ShadowTerm);
    term_request.read_depth = true;
    let frame = render(&mut base, &term_request)?;
    let depth = frame.depth.as_ref().ok_or("no depth readback")?;
    let visibility = visibility(&root.join("assets"), scene, &term_request, depth, &frame.image)?;
    let visible = &visibility.visible;

    // Fully lit (nothing receives a shadow) and ambient only (no direct light), composed
    // with the exact visibility: shade = ambient + v (diffuse + specular) + emission.
    let mut lit_scene = scene.clone();
    lit_scene.objects.iter_mut().for_each(|o| o.receives_shadow = false);
    let lit = render(&mut renderer(gpu, lit_scene, root, reference)?, &request(scene, time, View::Final))?.image;
    let mut dark_scene = scene.clone();
    if let Some(l) = dark_scene.light.as_mut() {
        l.diffuse = [0.0; 3];
        l.specular = [0.0; 3];
    }
    let dark = render(&mut renderer(gpu, dark_scene, root, reference)?, &request(scene, time, View::Final))?.image;
    let pixels = lit
        .pixels
        .iter()
        .zip(&dark.pixels)
        .zip(visible)
        .map(|((l, a), v)| match v {
            Some(false) => *a,
            _ => *l,
        })
        .collect();
    let final_image = FloatImage { width: SIZE.0, height: SIZE.1, pixels }.to_rgba8();
    Ok(Truth { time, visibility, term: frame.image, final_image })
}

/// Measures `configs` at the light positions `times`; `progress` is told each finished one.
pub fn sweep(
    gpu: &Gpu,
    root: &Path,
    configs: &[Config],
    times: &[f64],
    mut progress: impl FnMut(&Row),
) -> Result<Vec<Row>, String> {
    let scene = Scene::load(&root.join("tasks/scenes/shadow.json")).map_err(|e| e.to_string())?;
    let lab = scene.lab;
    let reference = lab.load(&root.join("solutions")).map_err(|d| d[0].to_string())?;
    let truths: Vec<Truth> =
        times.iter().map(|&t| truth(gpu, root, &scene, &reference, t)).collect::<Result<_, _>>()?;

    let mut rows = Vec::new();
    for &Config { map_size, filter, bias } in configs {
        let mut config = scene.clone();
        let shadow = config.light.as_mut().and_then(|l| l.shadow.as_mut()).ok_or("the scene has no shadow")?;
        shadow.map_size = map_size;
        shadow.bias = bias;
        shadow.kernel = filter.kernel().unwrap_or_default();
        let mut r = renderer(gpu, config.clone(), root, &reference)?;
        let mut row = Row {
            map_size,
            filter,
            bias,
            pixels: 0,
            false_shadow: 0,
            missing_shadow: 0,
            visibility_rmse: 0.0,
            flip_mean: 0.0,
            millis: 0.0,
        };
        let (mut squared, mut times) = (0.0, Vec::new());
        for truth in &truths {
            let pcf = Some(filter != Filter::Hard);
            let mut term_request = request(&config, truth.time, View::ShadowTerm);
            term_request.pcf = pcf;
            let term = render(&mut r, &term_request)?.image;
            let c = classify(truth, &term);
            row.pixels += c.pixels;
            row.false_shadow += c.false_shadow;
            row.missing_shadow += c.missing_shadow;
            squared += c.squared;
            let mut final_request = request(&config, truth.time, View::Final);
            final_request.pcf = pcf;
            let image = render(&mut r, &final_request)?.image.to_rgba8();
            row.flip_mean += f64::from(metric::flip_mean(&truth.final_image, &image));
            // Timed frames move the light by a hair, so each draws its shadow map,
            // as an animated light does.
            let mut frame_times: Vec<f64> = (1..=TIMED)
                .map(|k| {
                    final_request.time = truth.time + k as f64 * 1e-4;
                    render(&mut r, &final_request).map(|f| f.timings.frame().as_secs_f64() * 1e3)
                })
                .collect::<Result<_, _>>()?;
            frame_times.sort_by(f64::total_cmp);
            times.push(frame_times[TIMED / 2]);
        }
        row.visibility_rmse = (squared / row.pixels.max(1) as f64).sqrt();
        row.flip_mean /= truths.len() as f64;
        times.sort_by(f64::total_cmp);
        row.millis = times[times.len() / 2];
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}
