//! Draws a scene with a lab's shaders into offscreen targets and reads the result back.

use crate::assets::Assets;
use crate::frame::{Frame, Timings};
use crate::gpu::Gpu;
use crate::inspect::Reading;
use crate::labs::{CheckedLab, Draw, InspectorError, Lab, PcfKernel, Programs, TextureKind};
use crate::math::NonFiniteMatrix;
use crate::mesh::{GpuMesh, MeshData, MeshError};
use crate::passes::ColourTarget;
use crate::passes::bindings::{self, Layouts};
use crate::passes::depth_view::DepthViewPass;
use crate::passes::inspect as probe;
use crate::passes::mesh_pass::MeshPass;
use crate::passes::shadow_map::{ShadowMap, ShadowMapPass};
use crate::passes::uniforms::{
    CameraUniform, DepthViewUniform, LightUniform, ObjectUniform, ShadowParamsUniform, TextureParamsUniform, size_of,
};
use crate::picture::{DepthImage, FloatImage};
use crate::plan::{Pass, Plan};
use crate::request::RenderRequest;
use crate::scene::{FrameState, InvalidCamera, InvalidSampling, InvalidScene, Sampling, Scene};
use crate::shader::{BindingKind, Diagnostic, Resource, ShaderSet, SourceFile};
use crate::target::{self, PendingDepth, PendingImage, Targets};
use crate::texture::{SharedTexture, SharedTextures, TextureError};
use crate::timer::{GpuTimer, PendingTime, Stamp};
use crate::view::View;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;
use web_time::Instant;

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error(transparent)]
    Texture(#[from] TextureError),
    #[error(transparent)]
    Matrix(#[from] NonFiniteMatrix),
    #[error("{}", .0.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("\n"))]
    Shaders(Vec<Diagnostic>),
    #[error("no shaders loaded yet")]
    NoShaders,
    #[error("viewport {width}x{height} is not drawable: each side must be 1..={max}")]
    Viewport { width: u32, height: u32, max: u32 },
    #[error(transparent)]
    Scene(#[from] InvalidScene),
    #[error(transparent)]
    Sampling(#[from] InvalidSampling),
    #[error(transparent)]
    Camera(#[from] InvalidCamera),
    #[error("the {lab} lab has no {view:?} view")]
    NoView { lab: Lab, view: View },
    #[error("the {lab} lab's scene has no texture: it samples {}", if *.cube { "a cube map" } else { "an image" })]
    NoTexture { lab: Lab, cube: bool },
    #[error("the {lab} lab samples {}, and the scene's texture is {}", if *.cube { "a cube map" } else { "an image" }, if *.cube { "an image" } else { "a cube map" })]
    WrongTexture { lab: Lab, cube: bool },
    #[error(
        "the texture cannot be drawn {size} texels a side: its asset is {asset}, and each size below halves the one above"
    )]
    TextureSize { size: u32, asset: u32 },
    #[error("the camera's depth can be read back only with MSAA off")]
    DepthWithMsaa,
    /// A lab whose table names a resource this renderer does not make for it.
    #[error("the {lab} lab binds {resource}, which the renderer has not made for it")]
    Unbound { lab: Lab, resource: Resource },
    #[error("the GPU reported: {0}")]
    Gpu(String),
    #[error(transparent)]
    Readback(#[from] target::ReadbackError),
    #[error(transparent)]
    Inspector(#[from] InspectorError),
    #[error("the crop {crop:?} of the {width}x{height} picture is empty, reaches outside it or starts at an odd pixel")]
    Crop { crop: crate::request::Crop, width: u32, height: u32 },
    #[error("pixel ({}, {}) is outside the {width}x{height} picture", .pixel[0], .pixel[1])]
    PixelOutside { pixel: [u32; 2], width: u32, height: u32 },
    /// The device has no storage buffer a fragment shader may write (WebGL2), which the pixel
    /// inspector's readings go into.
    #[error(
        "the pixel inspector writes its readings into a storage buffer, which this device does not have (WebGL2 \
         offers none): it inspects pixels in a browser with WebGPU, or in the native workbench"
    )]
    NoInspector,
}

/// Per-object GPU state: its uniform buffer and the bind group that shows it to every pass.
struct ObjectSlot {
    mesh: String,
    casts_shadow: bool,
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// What a lab with a shadow pass adds: the depth map, the samplers that read it, its
/// parameters and the light's bind group for drawing it.
struct ShadowResources {
    params: wgpu::Buffer,
    /// A 1x1 placeholder at the far plane until a plan needs the real map.
    map: ShadowMap,
    /// What the map was last drawn from; the same light, casters and shaders reuse it.
    drawn_from: Option<u64>,
    light_bind_group: wgpu::BindGroup,
    nearest: wgpu::Sampler,
    /// The comparison sampler: comparing the nearest texel, or blending the four nearest
    /// compares (the 2x2 hardware kernel's, [`PcfKernel::linear_compare`]).
    compare: wgpu::Sampler,
    compare_linear: wgpu::Sampler,
}

/// What a textured lab adds: the texture, shared with the device's other renderers (with mips
/// once they are asked for, and the mip-level debug texture once shown), and the texture
/// parameters, where the lab binds them.
struct TextureResources {
    shared: Arc<SharedTexture>,
    params: Option<wgpu::Buffer>,
}

/// What [`Renderer::prepare`] decided for a request.
struct Prepared {
    plan: Plan,
    samples: u32,
    redraw_shadow_map: bool,
}

/// A frame drawn and waited for: its plan and sample count, the passes that ran and how long
/// encoding, submitting and waiting took.
struct Drawn {
    plan: Plan,
    samples: u32,
    passes: Vec<Pass>,
    render: Duration,
}

/// Group 0 depends on the sampler settings, the debug mode and which shadow map is bound; it
/// is rebuilt when they change.
#[derive(Clone, Copy, PartialEq, Eq)]
struct FrameKey {
    sampling: Sampling,
    mip_debug: bool,
    shadow_map_size: u32,
    /// The texture's mip level drawn as its level 0 ([`Renderer::texture_level`]).
    texture_level: u32,
    /// The bits of the normal map's strength (`Texturing::normal_strength`).
    normal_strength: u64,
    /// The comparison sampler filters linearly ([`PcfKernel::linear_compare`]).
    linear_compare: bool,
}

pub struct Renderer {
    gpu: Gpu,
    scene: Scene,
    lab: Lab,
    layouts: Layouts,
    meshes: HashMap<String, GpuMesh>,
    objects: Vec<ObjectSlot>,
    camera: wgpu::Buffer,
    /// Where the lab binds the light.
    light: Option<wgpu::Buffer>,
    /// Where the lab draws a shadow map.
    shadow: Option<ShadowResources>,
    texture: Option<TextureResources>,
    frame: Option<(FrameKey, wgpu::BindGroup)>,
    /// Made the first time the depth map is shown.
    depth_view: Option<DepthViewPass>,
    programs: Option<Programs>,
    /// The files `programs` were compiled from, when they came through
    /// [`Renderer::set_shaders`]: the same text again needs no compiling, and another PCF
    /// kernel is put into them.
    loaded: Option<ShaderSet>,
    /// `programs` with another PCF kernel put in ([`PcfKernel::put_into`]), the last asked for.
    with_kernel: Option<(PcfKernel, Programs)>,
    /// The kernel the frame being drawn runs.
    kernel: PcfKernel,
    /// How many shader sets were compiled into programs: what tells a reload that cost nothing
    /// (the same text saved again) from one that compiled.
    compilations: u64,
    /// Frame times from the GPU's timestamps, where the device has them.
    timer: Option<GpuTimer>,
    targets: Option<Targets>,
    /// What every frame is drawn into, for the renderer's life (its pipelines are made for it).
    colour: ColourTarget,
    /// The request whose picture the colour target holds, drawn by [`Renderer::draw`] with the
    /// programs in use and nothing drawn, inspected or compiled since.
    holds: Option<RenderRequest>,
    /// How many frames were encoded (inspections not counted).
    frames: u64,
}

/// The programs a frame runs: those with `kernel` put in, where they are the ones made, or
/// the code's own.
fn running<P>(own: Option<P>, with_kernel: Option<(PcfKernel, P)>, kernel: PcfKernel) -> Option<P> {
    match with_kernel {
        Some((made, programs)) if made == kernel => Some(programs),
        _ => own,
    }
}

fn uniform_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

impl Renderer {
    /// Uploads the scene's meshes and textures and creates its buffers; shaders come with
    /// [`Renderer::set_shaders`].
    pub fn new(gpu: &Gpu, scene: Scene, assets: &(impl Assets + ?Sized)) -> Result<Self, RenderError> {
        Self::sharing(&SharedTextures::new(gpu), scene, assets)
    }

    /// A renderer on the device of `textures` that samples the textures there, uploading those
    /// not there yet: renderers of one scene share them.
    pub fn sharing(
        textures: &SharedTextures,
        scene: Scene,
        assets: &(impl Assets + ?Sized),
    ) -> Result<Self, RenderError> {
        Self::sharing_for(textures, scene, assets, ColourTarget::Float)
    }

    /// [`Renderer::sharing`], drawing into a `colour` target: [`ColourTarget::Display`] for
    /// pictures that are only shown.
    pub fn sharing_for(
        textures: &SharedTextures,
        scene: Scene,
        assets: &(impl Assets + ?Sized),
        colour: ColourTarget,
    ) -> Result<Self, RenderError> {
        let gpu = textures.gpu();
        scene.validate()?;
        let lab = scene.lab;
        let device = &gpu.device;
        let layouts = Layouts::new(device, lab.main_pass_bindings());

        let state = FrameState::at(&scene, 0.0, 1.0)?;
        let mut meshes = HashMap::new();
        for object in &state.objects {
            if !meshes.contains_key(&object.mesh) {
                let data = MeshData::load(assets, &object.mesh)?;
                meshes.insert(object.mesh.clone(), GpuMesh::upload(device, &gpu.queue, &object.mesh, &data));
            }
        }
        let objects = state
            .objects
            .iter()
            .map(|o| {
                let buffer = uniform_buffer(device, &o.mesh, size_of::<ObjectUniform>());
                let entries = bindings::entries(layouts.main_pass, 1, |r, _| {
                    (r == Resource::Object).then(|| buffer.as_entire_binding())
                })
                .map_err(|resource| RenderError::Unbound { lab, resource })?;
                let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(&o.mesh),
                    layout: &layouts.object,
                    entries: &entries,
                });
                Ok(ObjectSlot { mesh: o.mesh.clone(), casts_shadow: o.casts_shadow, buffer, bind_group })
            })
            .collect::<Result<_, RenderError>>()?;

        let light = lab.binds(Resource::Light).then(|| uniform_buffer(device, "light", size_of::<LightUniform>()));
        let shadow = match (&light, lab.has_shadow_map()) {
            (Some(light), true) => Some(
                ShadowResources::new(gpu, &layouts, light)
                    .map_err(|resource| RenderError::Unbound { lab, resource })?,
            ),
            (None, true) => return Err(RenderError::Unbound { lab, resource: Resource::Light }),
            (_, false) => None,
        };
        let texture = match (lab.texture(), &scene.texture) {
            (None, _) => None,
            (Some(kind), None) => return Err(RenderError::NoTexture { lab, cube: kind == TextureKind::Cube }),
            (Some(kind), Some(t)) => {
                let shared = textures.get(assets, &t.source)?;
                if (kind == TextureKind::Cube) != shared.data.cube {
                    return Err(RenderError::WrongTexture { lab, cube: kind == TextureKind::Cube });
                }
                let params = lab.binds(Resource::TextureParams).then(|| {
                    let params = uniform_buffer(device, "texture params", size_of::<TextureParamsUniform>());
                    let uniform = TextureParamsUniform { uv_repeat: t.uv_repeat as f32, _pad: [0.0; 3] };
                    gpu.queue.write_buffer(&params, 0, bytemuck::bytes_of(&uniform));
                    params
                });
                Some(TextureResources { shared, params })
            }
        };

        Ok(Self {
            gpu: gpu.clone(),
            camera: uniform_buffer(device, "camera", size_of::<CameraUniform>()),
            light,
            depth_view: None,
            scene,
            lab,
            layouts,
            meshes,
            objects,
            shadow,
            texture,
            frame: None,
            programs: None,
            loaded: None,
            with_kernel: None,
            kernel: PcfKernel::default(),
            compilations: 0,
            timer: GpuTimer::new(gpu),
            targets: None,
            colour,
            holds: None,
            frames: 0,
        })
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn lab(&self) -> Lab {
        self.lab
    }

    /// Compiles `set`, unless it is the text (and paths) already in use. On failure the
    /// previous shaders stay in use and the diagnostics are returned; the renderer keeps
    /// drawing the last good version.
    pub fn set_shaders(&mut self, set: &ShaderSet) -> Result<(), Vec<Diagnostic>> {
        let same =
            |a: &Arc<SourceFile>, b: &Arc<SourceFile>| Arc::ptr_eq(a, b) || (a.path == b.path && a.text == b.text);
        let files = set.files();
        let loaded = self.loaded.as_ref().map_or(&[][..], ShaderSet::files);
        if self.programs.is_some() && files.len() == loaded.len() && files.iter().zip(loaded).all(|(a, b)| same(a, b)) {
            return Ok(());
        }
        let checked = self.lab.check(set)?;
        self.set_checked_shaders(checked)?;
        self.loaded = Some(set.clone());
        Ok(())
    }

    /// The device half of [`Renderer::set_shaders`], for callers that checked elsewhere.
    pub fn set_checked_shaders(&mut self, checked: CheckedLab) -> Result<(), Vec<Diagnostic>> {
        if checked.lab() != self.lab {
            let message = format!("shaders of the {} lab given to a renderer of the {} lab", checked.lab(), self.lab);
            return Err(vec![Diagnostic::whole_file(
                std::path::Path::new(self.lab.name()),
                crate::shader::Stage::Load,
                message,
            )]);
        }
        let programs = checked.create(&self.gpu, &self.layouts, self.scene.msaa.samples(), self.colour)?;
        self.programs = Some(programs);
        self.holds = None;
        self.compilations += 1;
        self.loaded = None;
        self.with_kernel = None;
        Ok(())
    }

    /// Forgets the programs, so that nothing is drawn until shaders are set again: for a
    /// renderer whose code has been replaced elsewhere by code that does not take here, where
    /// drawing the code before would show what the student no longer has.
    pub fn drop_shaders(&mut self) {
        self.programs = None;
        self.loaded = None;
        self.with_kernel = None;
        self.holds = None;
    }

    /// How many frames this renderer has drawn: a picture [`Renderer::draw`] held already is
    /// not drawn again, and inspections are not frames.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// How many shader sets this renderer has compiled into programs (failed ones not counted).
    pub fn compilations(&self) -> u64 {
        self.compilations
    }

    /// Loads the lab's files from `root` and compiles them.
    pub fn load_shaders(&mut self, root: &Path) -> Result<(), Vec<Diagnostic>> {
        let set = self.lab.load(root)?;
        self.set_shaders(&set)
    }

    pub fn plan(&self, request: &RenderRequest) -> Plan {
        let scene = request.tuning.applied(&self.scene);
        // A size the texture cannot be drawn at fails the frame ([`Self::prepare`]).
        let level = self.texture_level(&scene).unwrap_or(0);
        let texture_size = self.texture.as_ref().map(|t| t.shared.data.size >> level);
        Plan::new(&scene, request, self.sampling(request), texture_size, self.colour)
    }

    /// Makes the frame run `kernel` as its PCF: the programs with it put in, compiled the first
    /// time it is asked for after a compile.
    fn use_kernel(&mut self, kernel: PcfKernel) -> Result<(), RenderError> {
        self.kernel = kernel;
        if kernel.is_the_labs() || self.with_kernel.as_ref().is_some_and(|(k, _)| *k == kernel) {
            return Ok(());
        }
        let shader = |message: String| {
            let path = std::path::Path::new(self.lab.name());
            RenderError::Shaders(vec![Diagnostic::whole_file(path, crate::shader::Stage::Load, message)])
        };
        let code = self.loaded.as_ref().ok_or_else(|| shader("no code to put the filter into".into()))?;
        let set = kernel.put_into(code).map_err(|e| shader(format!("the filter cannot be put into this code: {e}")))?;
        let checked = self.lab.check(&set).map_err(RenderError::Shaders)?;
        let programs = checked.create(&self.gpu, &self.layouts, self.scene.msaa.samples(), self.colour);
        self.with_kernel = Some((kernel, programs.map_err(RenderError::Shaders)?));
        Ok(())
    }

    /// The texture's mip level whose side is the size `scene` draws it at: 0 for the asset's
    /// own, or a size at least that (a scene without a texture too).
    fn texture_level(&self, scene: &Scene) -> Result<u32, RenderError> {
        let (Some(t), Some(size)) = (&self.texture, scene.texture.as_ref().and_then(|t| t.size)) else { return Ok(0) };
        let asset = t.shared.data.size;
        if size >= asset {
            return Ok(0);
        }
        match asset.checked_div(size) {
            Some(ratio) if ratio.is_power_of_two() && ratio * size == asset => Ok(ratio.trailing_zeros()),
            _ => Err(RenderError::TextureSize { size, asset }),
        }
    }

    fn sampling(&self, request: &RenderRequest) -> Sampling {
        request.sampling.or(self.scene.texture.as_ref().map(|t| t.sampling)).unwrap_or_default()
    }

    /// Validates `request`, writes the uniforms, decides whether the shadow map is drawn again
    /// and makes the frame's bind group and targets: what a frame and an inspection share.
    fn prepare(&mut self, request: &RenderRequest) -> Result<Prepared, RenderError> {
        // Whatever follows writes the uniforms and may draw into the targets or remake them.
        self.holds = None;
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        let (width, height) = (request.width, request.height);
        if !(1..=max).contains(&width) || !(1..=max).contains(&height) {
            return Err(RenderError::Viewport { width, height, max });
        }
        if let Some(crop) = request.crop.filter(|c| !c.fits(width, height)) {
            return Err(RenderError::Crop { crop, width, height });
        }
        let sampling = self.sampling(request);
        sampling.validate()?;
        let samples = request.msaa.samples();
        // The scene with the request's parameters: both renderers of a pair get the same.
        let scene = request.tuning.applied(&self.scene);
        let camera = request.camera.as_ref().unwrap_or(&scene.camera);
        camera.validate()?;
        let mut state = FrameState::with_camera(&scene, camera, request.time, f64::from(width) / f64::from(height))?;
        if let Some(crop) = request.crop {
            state.projection = crop.clip_transform(width, height) * state.projection;
        }
        let plan = self.plan(request);

        let queue = &self.gpu.queue;
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(&CameraUniform::new(&state)?));
        let mut shadow_map_size = 0;
        let mut redraw_shadow_map = false;
        let light = match &self.light {
            Some(buffer) => {
                let light = LightUniform::new(&state)?;
                queue.write_buffer(buffer, 0, bytemuck::bytes_of(&light));
                Some(light)
            }
            None => None,
        };
        let pcf = request.pcf.unwrap_or_else(|| scene.shadow().is_some_and(|s| s.pcf));
        // The kernel PCF runs: the lab's own where PCF is off.
        let kernel = scene.shadow().filter(|_| pcf).map(|s| s.kernel).unwrap_or_default();
        if let (Some(shadow), Some(light)) = (&mut self.shadow, light) {
            let params = ShadowParamsUniform::new(scene.shadow(), pcf);
            queue.write_buffer(&shadow.params, 0, bytemuck::bytes_of(&params));
            if let Some(size) = plan.shadow_map_size() {
                if shadow.map.size != size {
                    shadow.map = ShadowMap::new(&self.gpu, size);
                    shadow.drawn_from = None;
                }
                // The map depends on the light, the casters' placement and the text of the
                // shadow pass's module, not on the camera or the main pass's shaders: moving
                // the camera, or an edit to a file that module does not include, reuses it.
                let pass = self.programs.as_ref().and_then(|p| p.shadow_map.as_ref()).map(ShadowMapPass::source);
                let mut h = std::collections::hash_map::DefaultHasher::new();
                std::hash::Hash::hash(&(bytemuck::bytes_of(&light), pass), &mut h);
                for o in state.objects.iter().filter(|o| o.casts_shadow) {
                    std::hash::Hash::hash(&o.model.to_cols_array().map(f64::to_bits), &mut h);
                }
                let key = std::hash::Hasher::finish(&h);
                redraw_shadow_map = shadow.drawn_from != Some(key);
                shadow.drawn_from = Some(key);
            }
            shadow_map_size = shadow.map.size;
        }
        for (slot, object) in self.objects.iter().zip(&state.objects) {
            queue.write_buffer(&slot.buffer, 0, bytemuck::bytes_of(&ObjectUniform::new(object)?));
        }
        let texture_level = self.texture_level(&scene)?;
        let normal_strength = scene.texture.as_ref().and_then(|t| t.normal_strength).unwrap_or(1.0).to_bits();
        let linear_compare = kernel.linear_compare();
        let key = FrameKey {
            sampling,
            mip_debug: request.mip_debug,
            shadow_map_size,
            texture_level,
            normal_strength,
            linear_compare,
        };
        self.use_kernel(kernel)?;
        self.prepare_frame_bind_group(key)?;

        let [width, height] = request.target_size();
        if self.targets.as_ref().is_none_or(|t| (t.width, t.height, t.samples) != (width, height, samples)) {
            self.targets = Some(Targets::new(&self.gpu.device, width, height, samples, self.colour));
        }
        Ok(Prepared { plan, samples, redraw_shadow_map })
    }

    /// Draws `request` into the renderer's colour target (display values, see [`ColourTarget`]) and
    /// returns it, without waiting for the GPU or reading the picture back: for showing the
    /// picture where it is, as the browser's workbench does, where nothing may block on the
    /// GPU. The target is the renderer's own and is drawn over by its next frame.
    ///
    /// The request the target holds already (drawn last by this function, with the same
    /// programs) is not drawn again: the reference's picture while the student edits, which
    /// on a CPU adapter costs its whole main pass in the frame that shows the edit.
    pub fn draw(&mut self, request: &RenderRequest) -> Result<&wgpu::Texture, RenderError> {
        if self.holds.as_ref() != Some(request) {
            self.draw_anew(request)?;
            self.holds = Some(request.clone());
        }
        Ok(&self.targets.as_ref().expect("targets were drawn").color)
    }

    /// Draws `request` into the colour target, whatever it holds.
    fn draw_anew(&mut self, request: &RenderRequest) -> Result<&wgpu::Texture, RenderError> {
        let Prepared { plan, samples, redraw_shadow_map } = self.prepare(request)?;
        self.encode_checked(|s, device| s.encode(device, &plan, request, samples, redraw_shadow_map))?;
        self.frames += 1;
        Ok(&self.targets.as_ref().expect("targets were just created").color)
    }

    /// Draws `request` and starts copying the picture back, without waiting for either: for a
    /// caller that must not block, such as a browser's event loop (the page's Check). Later
    /// frames may be drawn before the picture is taken; the copy was queued first.
    pub fn render_later(&mut self, request: &RenderRequest) -> Result<PendingImage, RenderError> {
        let picture = self.draw_anew(request)?.clone();
        Ok(PendingImage::new(&self.gpu, &picture))
    }

    /// Draws `request` and starts reading its GPU time back, without waiting for either:
    /// `None` where the device has no timestamp queries.
    pub fn time_later(&mut self, request: &RenderRequest) -> Result<Option<PendingTime>, RenderError> {
        self.draw_anew(request)?;
        let Some(timer) = &self.timer else { return Ok(None) };
        Ok(Some(timer.read_later(&self.gpu)?))
    }

    /// [`Renderer::render_later`] with the camera's depth too, for `request.read_depth`
    /// without multisampling (the page's measurement against exact visibility).
    pub fn render_later_with_depth(
        &mut self,
        request: &RenderRequest,
    ) -> Result<(PendingImage, PendingDepth), RenderError> {
        if request.msaa.samples() > 1 {
            return Err(RenderError::DepthWithMsaa);
        }
        let picture = self.render_later(request)?;
        let targets = self.targets.as_ref().expect("targets were just created");
        Ok((picture, PendingDepth::new(&self.gpu, &targets.depth)))
    }

    /// [`Renderer::render`]'s picture in 8 bits for display, and its render time: the bytes
    /// `render(request)?.image.to_rgba8()` gives, made straight from the GPU's half floats
    /// (the workbench's view, where a frame's conversion to f32 and back cost as much as a
    /// fifth of it).
    pub fn render_rgba8(&mut self, request: &RenderRequest) -> Result<(image::RgbaImage, Duration), RenderError> {
        let Drawn { render, .. } = self.draw_and_wait(request)?;
        let targets = self.targets.as_ref().expect("targets were just created");
        Ok((target::read_colour_as_rgba8(&self.gpu, &targets.color)?, render))
    }

    pub fn render(&mut self, request: &RenderRequest) -> Result<Frame, RenderError> {
        let Drawn { plan, samples, passes, render } = self.draw_and_wait(request)?;
        let [width, height] = request.target_size();
        let gpu_time = self.timer.as_ref().and_then(|t| t.read(&self.gpu));

        let started = Instant::now();
        let targets = self.targets.as_ref().expect("targets were just created");
        let image = FloatImage { width, height, pixels: target::read_colour(&self.gpu, &targets.color)? };
        let shadow_map = match &self.shadow {
            Some(shadow) if request.read_shadow_map && plan.has_shadow_map() => {
                let values = shadow.map.read(&self.gpu)?;
                Some(DepthImage { size: shadow.map.size, values })
            }
            _ => None,
        };
        let depth = match (request.read_depth, samples) {
            (false, _) => None,
            (true, 1) => Some(target::read_depth32(&self.gpu, &targets.depth)?),
            (true, _) => return Err(RenderError::DepthWithMsaa),
        };
        Ok(Frame {
            image,
            shadow_map,
            depth,
            passes,
            timings: Timings { render, gpu: gpu_time, readback: started.elapsed() },
        })
    }

    /// Draws `request` and waits for the GPU: what [`Renderer::render`] and
    /// [`Renderer::render_rgba8`] read back from.
    fn draw_and_wait(&mut self, request: &RenderRequest) -> Result<Drawn, RenderError> {
        let Prepared { plan, samples, redraw_shadow_map } = self.prepare(request)?;
        let started = Instant::now();
        let passes = self.encode_checked(|s, device| s.encode(device, &plan, request, samples, redraw_shadow_map))?;
        self.frames += 1;
        self.gpu.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Gpu(e.to_string()))?;
        Ok(Drawn { plan, samples, passes, render: started.elapsed() })
    }

    /// What the lab's task functions compute at `pixel` of `request`'s picture: the scene drawn
    /// at that pixel alone with the lab's inspector module, which calls the loaded shaders'
    /// functions on the fragment the picture shows there.
    /// `pixel` counts in the picture made, a cropped request's part.
    pub fn inspect(&mut self, request: &RenderRequest, pixel: [u32; 2]) -> Result<Reading, RenderError> {
        let PendingReading { readback, lab, pixel } = self.inspect_later(request, pixel)?;
        let bytes = readback.bytes(Some(&self.gpu))?;
        Ok(reading(lab, pixel, &bytes))
    }

    /// [`Renderer::inspect`] without waiting: the reading comes once
    /// [`PendingReading::is_ready`] says so (the page's inspector, in a browser's event loop).
    pub fn inspect_later(&mut self, request: &RenderRequest, pixel: [u32; 2]) -> Result<PendingReading, RenderError> {
        let [width, height] = request.target_size();
        if pixel[0] >= width || pixel[1] >= height {
            return Err(RenderError::PixelOutside { pixel, width, height });
        }
        let writable = self.gpu.adapter.get_downlevel_capabilities().flags;
        if !writable.contains(wgpu::DownlevelFlags::FRAGMENT_WRITABLE_STORAGE)
            || self.gpu.device.limits().max_storage_buffers_per_shader_stage == 0
        {
            return Err(RenderError::NoInspector);
        }
        let Prepared { plan, redraw_shadow_map, .. } = self.prepare(request)?;
        let readback = self.encode_checked(|s, device| {
            let with_kernel = s.with_kernel.as_ref().map(|(k, p)| (*k, p));
            let programs = running(s.programs.as_ref(), with_kernel, s.kernel).ok_or(RenderError::NoShaders)?;
            let pass = programs.inspector(&s.gpu, &s.layouts, s.lab.spec().entry_points.0)?;
            let mut encoder =
                device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("inspector") });
            s.encode_shadow_map(&mut encoder, &plan, redraw_shadow_map, None);
            let targets = s.targets.as_ref().expect("targets exist before encoding");
            let frame = &s.frame.as_ref().expect("the frame bind group is prepared before encoding").1;
            let objects: Vec<_> = s.objects.iter().map(|o| (&s.meshes[&o.mesh], &o.bind_group)).collect();
            pass.encode(&s.gpu, &mut encoder, &targets.color_view, pixel, frame, &objects);
            s.gpu.queue.submit([encoder.finish()]);
            Ok(pass.read_later(&s.gpu)?)
        })?;
        Ok(PendingReading { readback, lab: self.lab, pixel })
    }

    /// Runs `encode` in an error scope. Any GPU error fails the call, and a shadow map drawn by
    /// failed commands is not the map its key describes, so it is forgotten.
    fn encode_checked<T>(
        &mut self,
        encode: impl FnOnce(&mut Self, &wgpu::Device) -> Result<T, RenderError>,
    ) -> Result<T, RenderError> {
        let (encoded, error) = {
            let gpu = self.gpu.clone();
            gpu.scoped(|device| encode(self, device))
        };
        let value = encoded?;
        let error = error.map(|e| e.to_string()).or_else(|| {
            let uncaptured = self.gpu.take_uncaptured_errors();
            (!uncaptured.is_empty()).then(|| uncaptured.join("\n"))
        });
        if let Some(e) = error {
            if let Some(shadow) = &mut self.shadow {
                shadow.drawn_from = None;
            }
            return Err(RenderError::Gpu(e));
        }
        Ok(value)
    }

    /// Draws the light's depth map when the plan needs it and `redraw` says the one drawn is
    /// stale; whether it drew.
    fn encode_shadow_map(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        plan: &Plan,
        redraw: bool,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> bool {
        let pass = self.programs.as_ref().and_then(|p| p.shadow_map.as_ref());
        let (Some(pass), Some(shadow)) = (pass, &self.shadow) else { return false };
        if !(plan.has_shadow_map() && redraw) {
            return false;
        }
        let casters = self.objects.iter().filter(|o| o.casts_shadow).map(|o| (&self.meshes[&o.mesh], &o.bind_group));
        pass.encode(encoder, &shadow.map, &shadow.light_bind_group, casters, timestamps);
        true
    }

    /// Makes group 0 for `key`, generating mip levels the first time a render samples them.
    fn prepare_frame_bind_group(&mut self, key: FrameKey) -> Result<(), RenderError> {
        if self.frame.as_ref().is_some_and(|(k, _)| *k == key) {
            return Ok(());
        }
        let device = &self.gpu.device;
        // The texture shown and its sampler, made for this key; the table says where they go.
        let texture = self.texture.as_ref().map(|t| {
            // A smaller size is a level of the chain, which is then uploaded.
            let chain = key.sampling.mipmaps || key.texture_level > 0;
            let strength = f64::from_bits(key.normal_strength);
            let shown =
                if key.mip_debug { t.shared.mip_colours() } else { t.shared.sampled_at_strength(strength, chain) };
            let view = shown.view(key.texture_level, key.sampling.mipmaps);
            (view, shown.sampler(device, key.sampling), t.params.as_ref())
        });
        let shadow = self.shadow.as_ref();
        let entries = bindings::entries(self.layouts.main_pass, 0, |resource, kind| match resource {
            Resource::Camera => Some(self.camera.as_entire_binding()),
            Resource::Light => self.light.as_ref().map(wgpu::Buffer::as_entire_binding),
            Resource::ShadowParams => shadow.map(|s| s.params.as_entire_binding()),
            Resource::ShadowMap => shadow.map(|s| wgpu::BindingResource::TextureView(s.map.view_for(kind))),
            Resource::ShadowSampler => shadow.map(|s| wgpu::BindingResource::Sampler(&s.nearest)),
            Resource::ShadowCompare => shadow.map(|s| {
                wgpu::BindingResource::Sampler(if key.linear_compare { &s.compare_linear } else { &s.compare })
            }),
            Resource::Texture => texture.as_ref().map(|(view, ..)| wgpu::BindingResource::TextureView(view)),
            Resource::TextureSampler => texture.as_ref().map(|(_, sampler, _)| wgpu::BindingResource::Sampler(sampler)),
            Resource::TextureParams => texture.as_ref().and_then(|(.., params)| params.map(|p| p.as_entire_binding())),
            Resource::Object | Resource::DepthViewParams | Resource::Probe => None,
        })
        .map_err(|resource| RenderError::Unbound { lab: self.lab, resource })?;
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &self.layouts.frame,
            entries: &entries,
        });
        self.frame = Some((key, bind_group));
        Ok(())
    }

    fn encode(
        &mut self,
        device: &wgpu::Device,
        plan: &Plan,
        request: &RenderRequest,
        samples: u32,
        redraw_shadow_map: bool,
    ) -> Result<Vec<Pass>, RenderError> {
        let with_kernel = self.with_kernel.as_mut().map(|(k, p)| (*k, p));
        let programs = running(self.programs.as_mut(), with_kernel, self.kernel).ok_or(RenderError::NoShaders)?;
        let lab = self.lab;
        let draw = lab.draw(request.view).ok_or(RenderError::NoView { lab, view: request.view })?;
        let main_pipeline = match draw {
            Draw::Fragment(entry) => Some(
                programs.main.pipeline(&self.gpu, entry, samples).map_err(|d| RenderError::Shaders(vec![d]))?.clone(),
            ),
            Draw::LightDepthMap => None,
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        // The passes as they run: the shadow map's only when it is not reused.
        let mut ran: Vec<Pass> = plan.passes.clone();
        let stamps = self.timer.as_ref().map(|t| t.writes(Stamp::Start));
        if !self.encode_shadow_map(&mut encoder, plan, redraw_shadow_map, stamps) {
            ran.retain(|p| !matches!(p, Pass::ShadowMap { .. }));
        }
        let targets = self.targets.as_ref().expect("targets exist before encoding");
        let frame = &self.frame.as_ref().expect("the frame bind group is prepared before encoding").1;
        {
            let shadow_pass_ran = ran.iter().any(|p| matches!(p, Pass::ShadowMap { .. }));
            let stamp = if shadow_pass_ran { Stamp::End } else { Stamp::Both };
            let mut pass =
                targets.begin_pass(&mut encoder, self.scene.clear_color, self.timer.as_ref().map(|t| t.writes(stamp)));
            match (&main_pipeline, &self.shadow) {
                (Some(pipeline), _) => {
                    let objects = self.objects.iter().map(|o| (&self.meshes[&o.mesh], &o.bind_group));
                    MeshPass::encode(pipeline, &mut pass, frame, objects);
                }
                (None, None) => return Err(RenderError::Unbound { lab, resource: Resource::ShadowMap }),
                (None, Some(shadow)) => {
                    let (near, far) = self.scene.shadow().map_or((0.1, 1.0), |s| (s.near as f32, s.far as f32));
                    let size = [request.width as f32, request.height as f32];
                    let origin = request.crop.map_or([0.0; 2], |c| [c.x as f32, c.y as f32]);
                    let params = DepthViewUniform { near, far, origin, size, _pad: [0.0; 2] };
                    if self.depth_view.is_none() {
                        self.depth_view =
                            Some(DepthViewPass::new(&self.gpu, self.colour).map_err(RenderError::Shaders)?);
                    }
                    let depth_view = self.depth_view.as_mut().expect("just made");
                    depth_view.encode(
                        device,
                        &mut pass,
                        samples,
                        shadow.map.view_for(BindingKind::DepthAsFloat),
                        params,
                    );
                }
            }
        }
        if let Some(timer) = &self.timer {
            timer.resolve(&mut encoder);
        }
        self.gpu.queue.submit([encoder.finish()]);
        Ok(ran)
    }

    /// The lab's sampled texture as last uploaded (none before a render sampled it), for
    /// tests and tools that inspect its mip levels.
    pub fn sampled_texture(&self) -> Option<wgpu::Texture> {
        self.texture.as_ref().and_then(|t| t.shared.uploaded())
    }
}

impl ShadowResources {
    fn new(gpu: &Gpu, layouts: &Layouts, light: &wgpu::Buffer) -> Result<Self, Resource> {
        let device = &gpu.device;
        let params = uniform_buffer(device, "shadow params", size_of::<ShadowParamsUniform>());
        // Until a plan needs the real map (and wherever none does), a 1x1 map cleared to the
        // far plane is bound, so everything is lit.
        let map = ShadowMap::new(gpu, 1);
        map.clear(gpu);
        let sampler = |label: &str, compare, filter| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some(label),
                address_mode_u: wgpu::AddressMode::ClampToEdge,
                address_mode_v: wgpu::AddressMode::ClampToEdge,
                mag_filter: filter,
                min_filter: filter,
                compare,
                ..Default::default()
            })
        };
        let entries = bindings::entries(bindings::SHADOW_PASS, 0, |r, _| {
            (r == Resource::Light).then(|| light.as_entire_binding())
        })?;
        let light_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow-pass light"),
            layout: &layouts.light,
            entries: &entries,
        });
        Ok(Self {
            params,
            map,
            drawn_from: None,
            light_bind_group,
            nearest: sampler("shadow sampler", None, wgpu::FilterMode::Nearest),
            compare: sampler("shadow compare", Some(wgpu::CompareFunction::LessEqual), wgpu::FilterMode::Nearest),
            compare_linear: sampler("shadow compare", Some(wgpu::CompareFunction::LessEqual), wgpu::FilterMode::Linear),
        })
    }
}

/// An inspection on its way back from the GPU (see [`Renderer::inspect_later`]).
pub struct PendingReading {
    readback: target::Readback,
    lab: Lab,
    pixel: [u32; 2],
}

impl PendingReading {
    /// Whether the values have arrived, without waiting.
    pub fn is_ready(&self, gpu: &Gpu) -> bool {
        self.readback.is_ready(gpu)
    }

    /// The reading, once [`PendingReading::is_ready`] said so.
    pub fn take(self) -> Result<Reading, RenderError> {
        let bytes = self.readback.bytes(None)?;
        Ok(reading(self.lab, self.pixel, &bytes))
    }
}

/// The lab's values in a copy of the inspector's probe buffer.
fn reading(lab: Lab, pixel: [u32; 2], bytes: &[u8]) -> Reading {
    let mut values = probe::values(bytes);
    if let Some(values) = &mut values {
        values.truncate(lab.inspector_values().len());
    }
    Reading { lab, pixel, values }
}
