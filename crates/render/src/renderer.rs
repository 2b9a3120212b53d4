//! Draws a scene with a lab's shaders into offscreen targets and reads the result back.

use crate::frame::{DepthImage, FloatImage, Frame, Timings};
use crate::gpu::Gpu;
use crate::lab::{CheckedPrograms, Lab, Programs};
use crate::math::NonFiniteMatrix;
use crate::mesh::{GpuMesh, MeshData, MeshError};
use crate::passes::bindings::Layouts;
use crate::passes::depth_view::DepthViewPass;
use crate::passes::lit::{LitPass, Output};
use crate::passes::shadow_map::ShadowMap;
use crate::passes::uniforms::{
    CameraUniform, DepthViewUniform, LightUniform, ObjectUniform, ShadowParamsUniform, size_of,
};
use crate::plan::{Plan, View};
use crate::scene::{FrameState, Msaa, Scene};
use crate::shader::{Diagnostic, ShaderSet};
use crate::target::{self, Targets};
use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

/// One picture to make.
#[derive(Clone, Copy, Debug)]
pub struct RenderRequest {
    /// Seconds since the scene's start (drives the light's orbit and the objects' spin).
    pub time: f64,
    pub width: u32,
    pub height: u32,
    pub msaa: Msaa,
    pub view: View,
    /// Overrides the scene's PCF switch.
    pub pcf: Option<bool>,
    /// Also read the light's depth map back into [`Frame::shadow_map`].
    pub read_shadow_map: bool,
}

impl RenderRequest {
    pub fn new(scene: &Scene, width: u32, height: u32, time: f64) -> Self {
        Self { time, width, height, msaa: scene.msaa, view: View::Final, pcf: None, read_shadow_map: false }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error(transparent)]
    Matrix(#[from] NonFiniteMatrix),
    #[error("{}", .0.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("\n"))]
    Shaders(Vec<Diagnostic>),
    #[error("no shaders loaded yet")]
    NoShaders,
    #[error("viewport {width}x{height} is not drawable: each side must be 1..={max}")]
    Viewport { width: u32, height: u32, max: u32 },
    #[error("{0}")]
    Scene(String),
    #[error("the GPU reported: {0}")]
    Gpu(String),
    #[error(transparent)]
    Readback(#[from] target::ReadbackError),
}

/// Per-object GPU state: its uniform buffer and the bind group that shows it to both passes.
struct ObjectSlot {
    mesh: String,
    casts_shadow: bool,
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

pub struct Renderer {
    gpu: Gpu,
    scene: Scene,
    lab: Lab,
    layouts: Layouts,
    meshes: HashMap<String, GpuMesh>,
    objects: Vec<ObjectSlot>,
    camera: wgpu::Buffer,
    light: wgpu::Buffer,
    shadow_params: wgpu::Buffer,
    shadow_map: ShadowMap,
    frame_bind_group: wgpu::BindGroup,
    light_bind_group: wgpu::BindGroup,
    depth_view: DepthViewPass,
    programs: Option<Programs>,
    targets: Option<Targets>,
}

impl Renderer {
    /// Uploads the scene's meshes and creates its buffers; shaders come with
    /// [`Renderer::set_shaders`].
    pub fn new(gpu: &Gpu, scene: Scene, assets: &Path) -> Result<Self, RenderError> {
        scene.validate().map_err(RenderError::Scene)?;
        let lab = Lab::from_name(&scene.lab).map_err(RenderError::Scene)?;
        let device = &gpu.device;
        let layouts = Layouts::new(device);

        let state = FrameState::at(&scene, 0.0, 1.0)?;
        let mut meshes = HashMap::new();
        for object in &state.objects {
            if !meshes.contains_key(&object.mesh) {
                let data = MeshData::load_obj(&assets.join("meshes").join(&object.mesh))?;
                meshes.insert(object.mesh.clone(), GpuMesh::upload(device, &object.mesh, &data));
            }
        }
        let uniform = |label: &str, size: u64| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let objects = state
            .objects
            .iter()
            .map(|o| {
                let buffer = uniform(&o.mesh, size_of::<ObjectUniform>());
                let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(&o.mesh),
                    layout: &layouts.object,
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
                });
                ObjectSlot { mesh: o.mesh.clone(), casts_shadow: o.casts_shadow, buffer, bind_group }
            })
            .collect();

        let camera = uniform("camera", size_of::<CameraUniform>());
        let light = uniform("light", size_of::<LightUniform>());
        let shadow_params = uniform("shadow params", size_of::<ShadowParamsUniform>());
        // A scene without a shadow-casting light still binds a map: 1x1 and cleared to the
        // far plane, so everything is lit.
        let plan = Plan::new(&scene, View::Final);
        let map_size = plan.passes.iter().find_map(|p| match p {
            crate::plan::Pass::ShadowMap { size } => Some(*size),
            _ => None,
        });
        let shadow_map = ShadowMap::new(device, map_size.unwrap_or(1));
        let sampler = |label: &str, compare| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some(label),
                address_mode_u: wgpu::AddressMode::ClampToEdge,
                address_mode_v: wgpu::AddressMode::ClampToEdge,
                mag_filter: wgpu::FilterMode::Nearest,
                min_filter: wgpu::FilterMode::Nearest,
                compare,
                ..Default::default()
            })
        };
        let shadow_sampler = sampler("shadow sampler", None);
        let shadow_compare = sampler("shadow compare", Some(wgpu::CompareFunction::LessEqual));
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &layouts.frame,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: shadow_params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(&shadow_map.view) },
                wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::Sampler(&shadow_sampler) },
                wgpu::BindGroupEntry { binding: 5, resource: wgpu::BindingResource::Sampler(&shadow_compare) },
            ],
        });
        let light_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow-pass light"),
            layout: &layouts.light,
            entries: &[wgpu::BindGroupEntry { binding: 1, resource: light.as_entire_binding() }],
        });
        let depth_view = DepthViewPass::new(gpu).map_err(RenderError::Shaders)?;

        let renderer = Self {
            gpu: gpu.clone(),
            scene,
            lab,
            layouts,
            meshes,
            objects,
            camera,
            light,
            shadow_params,
            shadow_map,
            frame_bind_group,
            light_bind_group,
            depth_view,
            programs: None,
            targets: None,
        };
        if map_size.is_none() {
            renderer.clear_shadow_map();
        }
        Ok(renderer)
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn lab(&self) -> Lab {
        self.lab
    }

    /// Compiles `set`. On failure the previous shaders stay in use and the diagnostics are
    /// returned; the renderer keeps drawing the last good version.
    pub fn set_shaders(&mut self, set: &ShaderSet) -> Result<(), Vec<Diagnostic>> {
        let checked = CheckedPrograms::check(set)?;
        self.set_checked_shaders(checked)
    }

    /// The device half of [`Renderer::set_shaders`], for callers that checked elsewhere.
    pub fn set_checked_shaders(&mut self, checked: CheckedPrograms) -> Result<(), Vec<Diagnostic>> {
        let programs = checked.create(&self.gpu, &self.layouts, self.scene.msaa.samples())?;
        self.programs = Some(programs);
        Ok(())
    }

    /// Loads the lab's files from `root` and compiles them.
    pub fn load_shaders(&mut self, root: &Path) -> Result<(), Vec<Diagnostic>> {
        let set = self.lab.load(root)?;
        self.set_shaders(&set)
    }

    pub fn plan(&self, view: View) -> Plan {
        Plan::new(&self.scene, view)
    }

    pub fn render(&mut self, request: &RenderRequest) -> Result<Frame, RenderError> {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        let (width, height) = (request.width, request.height);
        if !(1..=max).contains(&width) || !(1..=max).contains(&height) {
            return Err(RenderError::Viewport { width, height, max });
        }
        let samples = request.msaa.samples();
        let state = FrameState::at(&self.scene, request.time, f64::from(width) / f64::from(height))?;
        let plan = self.plan(request.view);

        let queue = &self.gpu.queue;
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(&CameraUniform::new(&state)?));
        queue.write_buffer(&self.light, 0, bytemuck::bytes_of(&LightUniform::new(&state)?));
        let pcf = request.pcf.unwrap_or_else(|| self.scene.shadow().is_some_and(|s| s.pcf));
        let params = ShadowParamsUniform::new(self.scene.shadow(), pcf);
        queue.write_buffer(&self.shadow_params, 0, bytemuck::bytes_of(&params));
        for (slot, object) in self.objects.iter().zip(&state.objects) {
            queue.write_buffer(&slot.buffer, 0, bytemuck::bytes_of(&ObjectUniform::new(object)?));
        }

        if self.targets.as_ref().is_none_or(|t| (t.width, t.height, t.samples) != (width, height, samples)) {
            self.targets = Some(Targets::new(&self.gpu.device, width, height, samples));
        }
        let started = Instant::now();
        let (encoded, error) = {
            let gpu = self.gpu.clone();
            gpu.scoped(|device| self.encode(device, &plan, request, samples))
        };
        encoded?;
        let render_error = error.map(|e| e.to_string()).or_else(|| {
            let uncaptured = self.gpu.take_uncaptured_errors();
            (!uncaptured.is_empty()).then(|| uncaptured.join("\n"))
        });
        if let Some(e) = render_error {
            return Err(RenderError::Gpu(e));
        }
        self.gpu.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Gpu(e.to_string()))?;
        let render = started.elapsed();

        let started = Instant::now();
        let targets = self.targets.as_ref().expect("targets were just created");
        let image = FloatImage { width, height, pixels: target::read_rgba16f(&self.gpu, &targets.color)? };
        let shadow_map = if request.read_shadow_map && plan.has_shadow_map() {
            let values = target::read_depth32(&self.gpu, &self.shadow_map.texture)?;
            Some(DepthImage { size: self.shadow_map.size, values })
        } else {
            None
        };
        Ok(Frame { image, shadow_map, timings: Timings { render, readback: started.elapsed() } })
    }

    fn encode(
        &mut self,
        device: &wgpu::Device,
        plan: &Plan,
        request: &RenderRequest,
        samples: u32,
    ) -> Result<(), RenderError> {
        let programs = self.programs.as_mut().ok_or(RenderError::NoShaders)?;
        let output = match request.view {
            View::Final => Some(Output::Colour),
            View::ShadowTerm => Some(Output::ShadowTerm),
            View::DepthMap => None,
        };
        let lit_pipeline = match output {
            Some(output) => Some(
                programs.lit.pipeline(&self.gpu, output, samples).map_err(|d| RenderError::Shaders(vec![d]))?.clone(),
            ),
            None => None,
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        let draws = |casters_only: bool| {
            self.objects
                .iter()
                .filter(move |o| !casters_only || o.casts_shadow)
                .map(|o| (&self.meshes[&o.mesh], &o.bind_group))
        };
        if plan.has_shadow_map() {
            programs.shadow_map.encode(&mut encoder, &self.shadow_map, &self.light_bind_group, draws(true));
        }
        let targets = self.targets.as_ref().expect("targets exist before encoding");
        {
            let mut pass = targets.begin_pass(&mut encoder, self.scene.clear_color);
            match &lit_pipeline {
                Some(pipeline) => LitPass::encode(pipeline, &mut pass, &self.frame_bind_group, draws(false)),
                None => {
                    let (near, far) = self.scene.shadow().map_or((0.1, 1.0), |s| (s.near as f32, s.far as f32));
                    let aspect = targets.width as f32 / targets.height as f32;
                    let params = DepthViewUniform { near, far, aspect, _pad: 0.0 };
                    self.depth_view.encode(device, &mut pass, samples, &self.shadow_map.view, params);
                }
            }
        }
        self.gpu.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// Clears the shadow map to the far plane (1.0): what a scene without casters samples.
    fn clear_shadow_map(&self) {
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clear shadow map"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.shadow_map.view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.gpu.queue.submit([encoder.finish()]);
    }
}
