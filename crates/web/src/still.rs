//! The window's panels, painted from copies while they do not change.
//!
//! On a CPU renderer (SwiftShader, where a browser has no GPU for the page) egui's text is
//! most of a window's frame: each glyph's fragments are sampled and blended, about 14 µs a
//! glyph's triangle (the task list and the instructions took 52 ms of a 140 ms frame
//! there). The page draws a frame at each key, at each picture drawn anew, at each verdict
//! that arrives, and mostly one panel changes while the others stay as they were. A panel is
//! drawn by egui's own renderer into a texture in the frame its shapes change, and copied to
//! the canvas texel for pixel (`shown`) in that frame and in each after it while its shapes
//! stay the same. In that frame rather than the next: egui asks for another frame after
//! every input event, and a key's editor drawn twice, by egui at the key and into its copy
//! in the frame after, was what the next key and the compile of the last one waited behind.
//! (A panel that changed in every frame would pay its copy's texels besides; none of the
//! page's does, beyond a few frames of a hover's fade.)
//!
//! The copy is the canvas's pixels: the panel is drawn at its place on a texture of the
//! canvas's format, cleared to the canvas's clear (the panels have no fill of their own), and
//! no other panel paints inside its rect. Only panels whose shapes are text, lines and fills
//! are copied: a paint callback or an image could change with the same shapes. The glyphs a
//! frame lays out reach egui's font texture only when eframe paints, after the UI: before a
//! copy is drawn, [`Atlas`] writes them there.

use crate::shown::{self, Values};
use eframe::egui_wgpu::{self, ScreenDescriptor, wgpu};
use egui::epaint::{ClippedShape, Shape};
use shadelab_widgets::PanelShapes;
use std::ops::Range;

/// The copies' ids, one per panel, below the pictures' (see `shown`).
fn copy_id(panel: usize) -> egui::TextureId {
    egui::TextureId::User(u64::MAX - 2 - panel as u64)
}

/// The panels as last painted, by their place in the window's list, and the font atlas as
/// their copies were drawn with it.
#[derive(Default)]
pub struct Still {
    panels: Vec<Option<Kept>>,
    atlas: Atlas,
}

/// A panel as it was painted, and its copy unless egui painted it.
struct Kept {
    shapes: Vec<ClippedShape>,
    /// Where it is on the canvas, in pixels.
    place: Place,
    /// The copy of `shapes` at `place`.
    copy: Option<Copy>,
}

/// A panel's copy, and the part of it that egui's painting covers.
struct Copy {
    texture: wgpu::Texture,
    /// The pixels of the canvas its triangles touch (none where it paints nothing): only they
    /// are copied, the rest of the panel is the canvas's clear already. Most of a panel is
    /// empty, and what a copy costs SwiftShader is its pixels.
    painted: Option<Place>,
}

/// A panel's pixels on the canvas: its rect rounded to them, within the canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Place {
    min: [u32; 2],
    size: [u32; 2],
}

impl Place {
    fn of(rect: egui::Rect, pixels_per_point: f32, canvas: egui::Rect) -> Option<Self> {
        let rect = rect.intersect(canvas);
        let min = (rect.min.to_vec2() * pixels_per_point).round();
        let max = (rect.max.to_vec2() * pixels_per_point).round();
        let size = max - min;
        (size.x >= 1.0 && size.y >= 1.0)
            .then_some(Self { min: [min.x as u32, min.y as u32], size: [size.x as u32, size.y as u32] })
    }

    /// The place in points.
    fn rect(self, pixels_per_point: f32) -> egui::Rect {
        let [x, y] = self.min.map(|v| v as f32 / pixels_per_point);
        let [w, h] = self.size.map(|v| v as f32 / pixels_per_point);
        egui::Rect::from_min_size(egui::pos2(x, y), egui::vec2(w, h))
    }
}

impl Still {
    /// Paints each of `panels` (this frame's, as the window noted them) that can be copied
    /// from its copy: the one it has if its shapes are those it was drawn with, else one drawn
    /// now. A panel is left to egui where it cannot be copied, or where the font texture
    /// cannot take this frame's glyphs yet (see [`Atlas::write`]); its copy is drawn in a
    /// later frame then. `clear` is the canvas's clear colour. The number of panels painted
    /// from copies.
    pub fn paint(
        &mut self,
        ctx: &egui::Context,
        render_state: &egui_wgpu::RenderState,
        panels: &[PanelShapes],
        clear: [f32; 4],
    ) -> usize {
        let pixels_per_point = ctx.pixels_per_point();
        let canvas = ctx.content_rect();
        self.panels.resize_with(panels.len().max(self.panels.len()), || None);
        // Whether the font texture holds every glyph laid out so far: found out once, when a
        // copy is first to be drawn (the whole window is laid out by then).
        let mut glyphs_written = None;
        let mut copied = 0;
        for (i, panel) in panels.iter().enumerate() {
            let shapes: Vec<ClippedShape> = ctx.graphics(|g| {
                let Some(list) = g.get(panel.layer) else { return Vec::new() };
                list.all_entries().skip(panel.shapes.start).take(panel.shapes.len()).cloned().collect()
            });
            let slot = &mut self.panels[i];
            let place = Place::of(panel.rect, pixels_per_point, canvas);
            let (Some(place), true) = (place, !shapes.is_empty() && shapes.iter().all(copyable)) else {
                forget(slot, render_state, i);
                continue;
            };
            if slot.as_ref().is_some_and(|kept| kept.place != place) {
                forget(slot, render_state, i);
            }
            let copy = match slot.take() {
                Some(Kept { shapes: drawn, copy: Some(copy), .. }) if drawn == shapes => Some(copy),
                kept => {
                    // The texture of the same place is drawn again, and stays shown.
                    let texture = kept.and_then(|kept| kept.copy).map(|copy| copy.texture);
                    let shown = texture.is_some();
                    if *glyphs_written.get_or_insert_with(|| self.atlas.write(ctx, render_state)) {
                        let copy = draw(ctx, render_state, &shapes, place, clear, texture);
                        if !shown {
                            shown::show(render_state, copy_id(i), Some((&copy.texture, Values::Canvas)));
                        }
                        Some(copy)
                    } else {
                        if shown {
                            shown::show(render_state, copy_id(i), None);
                        }
                        None
                    }
                }
            };
            if let Some(copy) = &copy {
                let rect = place.rect(pixels_per_point);
                ctx.graphics_mut(|g| {
                    let list = g.entry(panel.layer);
                    for idx in panel.shapes.clone() {
                        list.reset_shape(egui::layers::ShapeIdx(idx));
                    }
                    // The copy laid over the whole panel, clipped to what egui paints of it.
                    if let Some(painted) = copy.painted {
                        let clip = painted.rect(pixels_per_point);
                        list.set(egui::layers::ShapeIdx(panel.shapes.start), clip, shown::paint(copy_id(i), rect));
                    }
                });
                copied += 1;
            }
            *slot = Some(Kept { shapes, place, copy });
        }
        for i in panels.len()..self.panels.len() {
            forget(&mut self.panels[i], render_state, i);
        }
        copied
    }
}

/// egui's font atlas as its texture on the GPU was last brought up to: eframe writes a frame's
/// new glyphs there only when it paints, after the UI, and a copy drawn during the UI needs
/// them now.
#[derive(Default)]
struct Atlas(Option<egui::ColorImage>);

impl Atlas {
    /// Writes to egui's font texture the rows of the atlas that differ from those it was last
    /// brought up to (all of them the first time): whether it holds every glyph laid out so
    /// far. Not where the texture is not there yet, or is of another size than the atlas
    /// (which has grown this frame: eframe makes the texture anew when it paints).
    ///
    /// Why rows that differ from the last writing suffice: the texture is what the atlas was at
    /// the end of the frame before (eframe's writing), which differs from the last writing
    /// only by glyphs laid out after it; the atlas now holds those glyphs, unless it was
    /// cleared since and nothing of it points there. (eframe writes the same glyphs again
    /// when it paints, which changes nothing.)
    fn write(&mut self, ctx: &egui::Context, render_state: &egui_wgpu::RenderState) -> bool {
        let image = ctx.fonts(|fonts| fonts.image());
        let mut renderer = render_state.renderer.write();
        let font = egui::TextureId::default();
        let Some((size, options)) = renderer.texture(&font).and_then(|texture| {
            let size = texture.texture.as_ref()?.size();
            Some(([size.width as usize, size.height as usize], texture.options?))
        }) else {
            self.0 = None;
            return false;
        };
        if size != image.size {
            self.0 = None;
            return false;
        }
        let rows = match &self.0 {
            Some(written) if written.size == image.size => differing_rows(written, &image),
            _ => 0..image.height(),
        };
        if !rows.is_empty() {
            let region = image.region_by_pixels([0, rows.start], [image.width(), rows.len()]);
            let delta = egui::epaint::ImageDelta::partial([0, rows.start], region, options);
            renderer.update_texture(&render_state.device, &render_state.queue, font, &delta);
        }
        self.0 = Some(image);
        true
    }
}

/// The rows from the first to the last where `a` and `b` (of one size) differ.
fn differing_rows(a: &egui::ColorImage, b: &egui::ColorImage) -> Range<usize> {
    let width = a.width();
    let differ = |y: &usize| a.pixels[y * width..][..width] != b.pixels[y * width..][..width];
    let Some(first) = (0..a.height()).find(differ) else { return 0..0 };
    let last = (first..a.height()).rev().find(differ).unwrap_or(first);
    first..last + 1
}

/// Drops the copy of panel `i`, if any.
fn forget(kept: &mut Option<Kept>, render_state: &egui_wgpu::RenderState, i: usize) {
    if kept.take().is_some_and(|kept| kept.copy.is_some()) {
        shown::show(render_state, copy_id(i), None);
    }
}

/// Whether a copy of `clipped` stays true while the shape stays the same: text (the font's
/// atlas only grows), lines and fills do; a paint callback or an image may change. (A shape
/// moved after tessellation is left to egui too: nothing in the window is.)
fn copyable(clipped: &ClippedShape) -> bool {
    fn still(shape: &Shape) -> bool {
        match shape {
            Shape::Vec(shapes) => shapes.iter().all(still),
            Shape::Callback(_) => false,
            shape => shape.texture_id() == egui::TextureId::default(),
        }
    }
    clipped.transform_after_tessellation == egui::emath::TSTransform::IDENTITY && still(&clipped.shape)
}

/// A texture of the canvas's format holding `shapes` (a panel's) as egui's renderer paints
/// them at `place` on a canvas cleared to `clear`: `texture` drawn again (one of the place's
/// size), or a new one.
fn draw(
    ctx: &egui::Context,
    render_state: &egui_wgpu::RenderState,
    shapes: &[ClippedShape],
    place: Place,
    clear: [f32; 4],
    texture: Option<wgpu::Texture>,
) -> Copy {
    let egui_wgpu::RenderState { device, target_format, .. } = render_state;
    let pixels_per_point = ctx.pixels_per_point();
    // Moved by whole pixels, so that egui's rounding to pixels falls as it does on the canvas.
    let offset = -egui::vec2(place.min[0] as f32, place.min[1] as f32) / pixels_per_point;
    let moved = shapes.iter().map(|clipped| {
        let mut moved = clipped.clone();
        moved.shape.translate(offset);
        moved.clip_rect = moved.clip_rect.translate(offset);
        moved
    });
    let primitives = ctx.tessellate(moved.collect(), pixels_per_point);
    let screen = ScreenDescriptor { size_in_pixels: place.size, pixels_per_point };
    let texture = texture.unwrap_or_else(|| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some("a panel's copy"),
            size: wgpu::Extent3d { width: place.size[0], height: place.size[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: *target_format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
    });
    paint(render_state, &texture.create_view(&Default::default()), &primitives, &screen, clear);
    Copy { texture, painted: painted(&primitives, pixels_per_point, place) }
}

/// The pixels of `place` that `primitives` (drawn at its top left corner) touch: within each
/// mesh's vertices and its clip, rounded out to whole pixels. None where there are none.
fn painted(primitives: &[egui::ClippedPrimitive], pixels_per_point: f32, place: Place) -> Option<Place> {
    let touched = primitives.iter().fold(egui::Rect::NOTHING, |touched, clipped| match &clipped.primitive {
        egui::epaint::Primitive::Mesh(mesh) => touched.union(mesh.calc_bounds().intersect(clipped.clip_rect)),
        egui::epaint::Primitive::Callback(_) => touched.union(clipped.clip_rect),
    });
    let size = place.size.map(|v| v as f32);
    let min = (touched.min.to_vec2() * pixels_per_point).floor().max(egui::Vec2::ZERO);
    let max = (touched.max.to_vec2() * pixels_per_point).ceil().min(egui::vec2(size[0], size[1]));
    (touched.is_positive() && min.x < max.x && min.y < max.y).then(|| Place {
        min: [place.min[0] + min.x as u32, place.min[1] + min.y as u32],
        size: [(max.x - min.x) as u32, (max.y - min.y) as u32],
    })
}

/// Paints `primitives` with egui's renderer into `view`, cleared to `clear` first, as eframe
/// paints a frame onto the canvas.
fn paint(
    render_state: &egui_wgpu::RenderState,
    view: &wgpu::TextureView,
    primitives: &[egui::ClippedPrimitive],
    screen: &ScreenDescriptor,
    clear: [f32; 4],
) {
    let egui_wgpu::RenderState { device, queue, .. } = render_state;
    let mut renderer = render_state.renderer.write();
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("egui's painting") });
    // For a copy, egui's buffers are written again by the frame's own painting, after this is
    // submitted.
    let mut commands = renderer.update_buffers(device, queue, &mut encoder, primitives, screen);
    {
        let [r, g, b, a] = clear.map(f64::from);
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui's painting"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        renderer.render(&mut pass, primitives, screen);
    }
    commands.push(encoder.finish());
    queue.submit(commands);
}

#[cfg(test)]
mod tests {
    use super::*;
    use shadelab_render::Gpu;
    use shadelab_render::target::{Subresource, read_rgba8};
    use std::sync::Arc;

    const SIZE: [u32; 2] = [320, 240];
    const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

    /// The panels' colour, as the page clears to it.
    fn clear() -> [f32; 4] {
        crate::app::clear_color(&egui::Visuals::light())
    }

    /// A window of two panels of text, a button and lines, as the page's are.
    fn window(ui: &mut egui::Ui, text: &str) -> Vec<PanelShapes> {
        let mut panels = Vec::new();
        shadelab_widgets::noted_panel(ui, &mut panels, |ui| {
            egui::Panel::left("tasks").resizable(true).show(ui, |ui| {
                ui.heading("Tasks");
                for i in 0..8 {
                    ui.label(format!("Task 2.{i}: the shadow coefficient"));
                }
                ui.separator();
                let _ = ui.button("Check");
            })
        });
        shadelab_widgets::noted_panel(ui, &mut panels, |ui| {
            egui::CentralPanel::default().show(ui, |ui| {
                ui.monospace(text);
            })
        });
        panels
    }

    /// One frame of the window as eframe paints it (the textures updated, then egui's meshes
    /// on the canvas cleared to its colour), with `still` painting the panels that did not
    /// change: the canvas's pixels and the number of panels painted from copies.
    fn frame(
        gpu: &Gpu,
        ctx: &egui::Context,
        state: &egui_wgpu::RenderState,
        mut still: Option<&mut Still>,
        text: &str,
    ) -> (Vec<u8>, usize) {
        let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(SIZE[0] as f32, SIZE[1] as f32));
        let input = egui::RawInput { screen_rect: Some(screen), ..Default::default() };
        let mut copied = 0;
        let mut output = ctx.run_ui(input, |ui| {
            let panels = window(ui, text);
            if let Some(still) = still.as_deref_mut() {
                copied = still.paint(ui.ctx(), state, &panels, clear());
            }
        });
        let primitives = ctx.tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);
        let canvas = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("the canvas"),
            size: wgpu::Extent3d { width: SIZE[0], height: SIZE[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = canvas.create_view(&Default::default());
        let descriptor = ScreenDescriptor { size_in_pixels: SIZE, pixels_per_point: output.pixels_per_point };
        {
            let mut renderer = state.renderer.write();
            for (id, deltas) in &output.textures_delta.set {
                for delta in deltas {
                    renderer.update_texture(&gpu.device, &gpu.queue, *id, delta);
                }
            }
        }
        paint(state, &view, &primitives, &descriptor, clear());
        {
            let mut renderer = state.renderer.write();
            for id in &output.textures_delta.free {
                renderer.free_texture(id);
            }
            output.textures_delta.clear();
        }
        (read_rgba8(gpu, &canvas, Subresource::default()).expect("the canvas reads back"), copied)
    }

    /// The pixels where `a` and `b` differ.
    fn differing(a: &[u8], b: &[u8]) -> usize {
        a.chunks(4).zip(b.chunks(4)).filter(|(a, b)| a != b).count()
    }

    #[test]
    fn a_panel_painted_from_its_copy_is_the_pixels_egui_paints() {
        let gpu = Gpu::headless().expect("lavapipe");
        let state = egui_wgpu::RenderState {
            adapter: gpu.adapter.clone(),
            available_adapters: Vec::new(),
            instance: wgpu::Instance::default(),
            device: gpu.device.clone(),
            queue: gpu.queue.clone(),
            target_format: FORMAT,
            renderer: Arc::new(egui::mutex::RwLock::new(egui_wgpu::Renderer::new(
                &gpu.device,
                FORMAT,
                // As the page paints (see `start`): without dithering, whose noise follows a
                // pixel's place on the target.
                egui_wgpu::RendererOptions { dithering: false, ..Default::default() },
            ))),
        };
        let ctx = egui::Context::default();
        ctx.all_styles_mut(|style| style.visuals.panel_fill = egui::Color32::TRANSPARENT);
        let code = "fn shade() -> f32 {\n    return 1.0;\n}";
        let mut still = Still::default();
        // egui's font texture is made as eframe paints the first frame, after its UI.
        assert_eq!(frame(&gpu, &ctx, &state, Some(&mut still), code).1, 0, "a copy without the font texture");
        // egui lays a new window out over its first frames.
        for _ in 0..3 {
            frame(&gpu, &ctx, &state, None, code);
        }
        let (painted, _) = frame(&gpu, &ctx, &state, None, code);
        for nth in ["drawn", "kept"] {
            let (copied, panels) = frame(&gpu, &ctx, &state, Some(&mut still), code);
            assert_eq!(panels, 2, "both panels are copies");
            assert_eq!(differing(&copied, &painted), 0, "a copy {nth} differs from egui's painting");
        }

        // An edit in the centre, of glyphs laid out for the first time in that frame (eframe
        // writes them to egui's font texture after the UI): the tasks stay the copy they were,
        // the centre's is drawn again in the frame of the edit, with the new glyphs.
        let edited = "fn shade() -> f32 {\n    return vec4(0.5, 7.25, 9.0, 6.0).w; // qjkxz\n}";
        let (changed, panels) = frame(&gpu, &ctx, &state, Some(&mut still), edited);
        assert_eq!(panels, 2, "both panels are copies");
        let (painted, _) = frame(&gpu, &ctx, &state, None, edited);
        assert!(differing(&painted, &frame(&gpu, &ctx, &state, None, code).0) > 0, "the edit shows");
        assert_eq!(differing(&changed, &painted), 0, "the centre's copy differs from egui's painting");
        let (kept, panels) = frame(&gpu, &ctx, &state, Some(&mut still), edited);
        assert_eq!(panels, 2);
        assert_eq!(differing(&kept, &painted), 0, "the centre's copy kept differs from egui's painting");
    }
}
