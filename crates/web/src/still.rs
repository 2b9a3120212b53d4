//! The window's panels that did not change, painted from copies.
//!
//! On a CPU renderer (SwiftShader, where a browser has no GPU for the page) egui's text is
//! most of a window's frame: each glyph's fragments are sampled and blended, about 14 µs a
//! glyph's triangle (the task list and the instructions took 52 ms of a 140 ms frame
//! there). The page draws a frame at each key, at each picture drawn anew, at each verdict
//! that arrives, and mostly one panel changes while the others stay as they were. A panel
//! whose shapes are those of the frame before is drawn once into a texture by egui's own
//! renderer, and from then on copied to the canvas texel for pixel (`shown`), as long as its
//! shapes stay the same. A panel that changes is painted by egui as before: a copy only
//! costs where it saves.
//!
//! The copy is the canvas's pixels: the panel is drawn at its place on a texture of the
//! canvas's format, cleared to the canvas's clear (the panels have no fill of their own), and
//! no other panel paints inside its rect. Only panels whose shapes are text, lines and fills
//! are copied: a paint callback or an image could change with the same shapes.

use crate::shown::{self, Values};
use eframe::egui_wgpu::{self, ScreenDescriptor, wgpu};
use egui::epaint::{ClippedShape, Shape};
use shadelab_widgets::PanelShapes;

/// The copies' ids, one per panel, below the pictures' (see `shown`).
fn copy_id(panel: usize) -> egui::TextureId {
    egui::TextureId::User(u64::MAX - 2 - panel as u64)
}

/// The panels of the frame before, by their place in the window's list.
#[derive(Default)]
pub struct Still(Vec<Option<Kept>>);

/// A panel as it was painted, and its copy once it did not change.
struct Kept {
    shapes: Vec<ClippedShape>,
    /// The frame that first painted them (egui's count): a copy is drawn in a later frame
    /// only, once that frame's painting has put their glyphs on the font's atlas (egui may run
    /// a frame's UI twice).
    frame: u64,
    /// Where it is on the canvas, in pixels.
    place: Place,
    /// The copy, once drawn.
    copy: Option<wgpu::Texture>,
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
    /// Paints from its copy each of `panels` (this frame's, as the window noted them) whose
    /// shapes are the frame before's, drawing the copy first where it has none yet; the other
    /// panels are kept as they are, for the next frame to compare with. `clear` is the
    /// canvas's clear colour. The number of panels painted from copies.
    pub fn paint(
        &mut self,
        ctx: &egui::Context,
        render_state: &egui_wgpu::RenderState,
        panels: &[PanelShapes],
        clear: [f32; 4],
    ) -> usize {
        let pixels_per_point = ctx.pixels_per_point();
        let canvas = ctx.content_rect();
        let frame = ctx.cumulative_frame_nr();
        self.0.resize_with(panels.len().max(self.0.len()), || None);
        let mut copied = 0;
        for (i, panel) in panels.iter().enumerate() {
            let shapes: Vec<ClippedShape> = ctx.graphics(|g| {
                let Some(list) = g.get(panel.layer) else { return Vec::new() };
                list.all_entries().skip(panel.shapes.start).take(panel.shapes.len()).cloned().collect()
            });
            let place = Place::of(panel.rect, pixels_per_point, canvas);
            let slot = &mut self.0[i];
            let (Some(place), true) = (place, !shapes.is_empty() && shapes.iter().all(copyable)) else {
                forget(slot, render_state, i);
                continue;
            };
            let Some(kept) = slot.as_mut().filter(|kept| kept.shapes == shapes && kept.place == place) else {
                forget(slot, render_state, i);
                *slot = Some(Kept { shapes, frame, place, copy: None });
                continue;
            };
            if kept.frame == frame {
                // First painted in this frame (its UI run again): egui paints it.
                continue;
            }
            if kept.copy.is_none() {
                let copy = draw(ctx, render_state, &shapes, place, clear);
                shown::show(render_state, copy_id(i), Some((&copy, Values::Canvas)));
                kept.copy = Some(copy);
            }
            let rect = place.rect(pixels_per_point);
            ctx.graphics_mut(|g| {
                let list = g.entry(panel.layer);
                for idx in panel.shapes.clone() {
                    list.reset_shape(egui::layers::ShapeIdx(idx));
                }
                list.set(egui::layers::ShapeIdx(panel.shapes.start), rect, shown::paint(copy_id(i), rect));
            });
            copied += 1;
        }
        for i in panels.len()..self.0.len() {
            forget(&mut self.0[i], render_state, i);
        }
        copied
    }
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
/// them at `place` on a canvas cleared to `clear`.
fn draw(
    ctx: &egui::Context,
    render_state: &egui_wgpu::RenderState,
    shapes: &[ClippedShape],
    place: Place,
    clear: [f32; 4],
) -> wgpu::Texture {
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
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("a panel's copy"),
        size: wgpu::Extent3d { width: place.size[0], height: place.size[1], depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: *target_format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    paint(render_state, &texture.create_view(&Default::default()), &primitives, &screen, clear);
    texture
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
        // egui lays a new window out over its first frames.
        for _ in 0..3 {
            frame(&gpu, &ctx, &state, None, code);
        }
        let (painted, _) = frame(&gpu, &ctx, &state, None, code);
        let mut still = Still::default();
        assert_eq!(frame(&gpu, &ctx, &state, Some(&mut still), code).1, 0, "nothing to compare with yet");
        for nth in ["drawn", "kept"] {
            let (copied, panels) = frame(&gpu, &ctx, &state, Some(&mut still), code);
            assert_eq!(panels, 2, "both panels are unchanged");
            assert_eq!(differing(&copied, &painted), 0, "a copy {nth} differs from egui's painting");
        }

        // An edit in the centre: the tasks stay a copy, the centre is painted by egui, and
        // once it stays it is a copy too.
        let edited = "fn shade() -> f32 {\n    return 0.5;\n}";
        let (painted, _) = frame(&gpu, &ctx, &state, None, edited);
        assert!(differing(&painted, &frame(&gpu, &ctx, &state, None, code).0) > 0, "the edit shows");
        let (changed, panels) = frame(&gpu, &ctx, &state, Some(&mut still), edited);
        assert_eq!(panels, 1, "the tasks are unchanged, the centre not");
        assert_eq!(differing(&changed, &painted), 0);
        let (copied, panels) = frame(&gpu, &ctx, &state, Some(&mut still), edited);
        assert_eq!(panels, 2);
        assert_eq!(differing(&copied, &painted), 0);
    }
}
