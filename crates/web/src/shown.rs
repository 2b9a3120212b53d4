//! The pictures on the page: each renderer's own colour target, painted by a pipeline of the
//! page's that copies its texels to the canvas, pixel for pixel; the panels that did not
//! change (`still`) are painted from their copies the same way.
//!
//! Why not egui's image: egui's shader (its texture filtering and dithering, every fragment
//! blended) costs a CPU renderer about four times a plain copy. On SwiftShader, what the page
//! runs on without a GPU, the two pictures of the shadow lab took 88 of the 140 ms of a window's
//! frame that way, and the frame that shows an edit waits for all of it.

use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor, wgpu};
use std::collections::HashMap;
use std::sync::OnceLock;

/// The pictures' ids, one per side, outside the range egui gives out (as the panels' copies'
/// are, below them): egui never draws them itself, [`paint`] does.
const IDS: [egui::TextureId; 2] = [egui::TextureId::User(u64::MAX - 1), egui::TextureId::User(u64::MAX)];

/// The driver's pictures as the page shows them, by side (yours, the reference's).
#[derive(Default)]
pub struct Shown([Option<wgpu::Texture>; 2]);

impl Shown {
    /// Takes the driver's pictures: a target made anew (another scene, a new size) is shown from
    /// now on, and a side the driver has no picture of (another lab opened) shows none, so that no
    /// picture of code no longer open is shown.
    pub fn register(&mut self, render_state: &egui_wgpu::RenderState, pictures: &[Option<wgpu::Texture>; 2]) {
        if self.0 == *pictures {
            return;
        }
        self.0 = pictures.clone();
        for (id, picture) in IDS.into_iter().zip(pictures) {
            show(render_state, id, picture.as_ref().map(|picture| (picture, Values::Display)));
        }
    }

    /// The pictures for the shared window, painted by [`paint`].
    pub fn textures(&self, heat_map: Option<&shadelab_widgets::HeatMap>) -> shadelab_widgets::Textures {
        let [student, reference] = [0, 1].map(|side| self.0[side].as_ref().map(|_| IDS[side]));
        let difference = heat_map.map(shadelab_widgets::HeatMap::texture);
        shadelab_widgets::Textures { student, reference, difference, paint }
    }
}

/// What a texture shown holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Values {
    /// Display values, in a format that is not sRGB (the pictures: the renderers' 8-bit targets).
    Display,
    /// What the canvas holds, in its own format (a copy of a panel egui painted).
    Canvas,
}

/// Shows `texture` under `id` (one of egui's user ids that egui never gives out) from now on,
/// or nothing under it.
pub fn show(render_state: &egui_wgpu::RenderState, id: egui::TextureId, texture: Option<(&wgpu::Texture, Values)>) {
    let mut renderer = render_state.renderer.write();
    let resources = &mut renderer.callback_resources;
    if !resources.contains::<Painter>() {
        resources.insert(Painter::new(&render_state.device, render_state.target_format));
    }
    let painter = resources.get_mut::<Painter>().expect("just inserted");
    match texture {
        Some((texture, values)) => painter.views.insert(id, (texture.create_view(&Default::default()), values)),
        None => painter.views.remove(&id),
    };
}

/// The texture shown under `texture` (see [`show`]) filling `rect`, which is its size in pixels.
pub fn paint(texture: egui::TextureId, rect: egui::Rect) -> egui::Shape {
    egui_wgpu::Callback::new_paint_callback(rect, Picture { texture, rect, bind_group: OnceLock::new() }).into()
}

/// The pipelines, and the views of the textures shown, kept in egui's renderer.
struct Painter {
    /// The copy of display values.
    display: wgpu::RenderPipeline,
    /// The copy of what a canvas that is sRGB holds (its texels load decoded, and are encoded
    /// again); on any other canvas that of display values.
    canvas: Option<wgpu::RenderPipeline>,
    views: HashMap<egui::TextureId, (wgpu::TextureView, Values)>,
}

impl Painter {
    fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::include_wgsl!("shown.wgsl"));
        // The pictures hold display values; an sRGB canvas encodes what it is given.
        let display = copy(device, &module, target, if target.is_srgb() { "fs_linear" } else { "fs_display" });
        let canvas = target.is_srgb().then(|| copy(device, &module, target, "fs_display"));
        Self { display, canvas, views: HashMap::new() }
    }

    fn pipeline(&self, values: Values) -> &wgpu::RenderPipeline {
        match values {
            Values::Canvas => self.canvas.as_ref().unwrap_or(&self.display),
            Values::Display => &self.display,
        }
    }
}

/// A pipeline that copies a texture's texels to `target` with `fragment`.
fn copy(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    target: wgpu::TextureFormat,
    fragment: &str,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("a copy on the page"),
        layout: None,
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: target,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// One picture painted in a frame: where its top left pixel is goes in a uniform.
struct Picture {
    texture: egui::TextureId,
    rect: egui::Rect,
    /// Made at `prepare`, with what the texture holds.
    bind_group: OnceLock<(wgpu::BindGroup, Values)>,
}

impl CallbackTrait for Picture {
    fn prepare(
        &self,
        device: &wgpu::Device,
        _queue: &wgpu::Queue,
        screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        use wgpu::util::DeviceExt;
        let Some(painter) = resources.get::<Painter>() else { return Vec::new() };
        let Some((view, values)) = painter.views.get(&self.texture) else { return Vec::new() };
        let origin = self.rect.min * screen.pixels_per_point;
        let origin = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("a picture's place"),
            contents: &[origin.x, origin.y, 0.0, 0.0].map(f32::to_le_bytes).concat(),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("a picture"),
            // Each pipeline's layout is its own (made from its shader).
            layout: &painter.pipeline(*values).get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(view) },
                wgpu::BindGroupEntry { binding: 1, resource: origin.as_entire_binding() },
            ],
        });
        let _ = self.bind_group.set((bind_group, *values));
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        let (Some(painter), Some((bind_group, values))) = (resources.get::<Painter>(), self.bind_group.get()) else {
            return;
        };
        render_pass.set_pipeline(painter.pipeline(*values));
        render_pass.set_bind_group(0, bind_group, &[]);
        render_pass.draw(0..3, 0..1);
    }
}
