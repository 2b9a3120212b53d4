//! The pictures in the session's compare mode, and what the pointer does on them: a click pins
//! a pixel for the inspector, a drag turns the camera, and near the wipe's line a drag moves
//! the line.

use crate::pictures::{PaintPicture, colour_difference_legend, corner_label, egui_image, flip_legend, pixel_marker};
use crate::pictures::{side_by_side, wipe, wipe_drag};
use shadelab_render::CompareMode;
use shadelab_workbench::{Event, Heat, Session};

/// The textures the app shows the pictures from, each once it has one.
#[derive(Clone, Copy, Debug)]
pub struct Textures {
    pub student: Option<egui::TextureId>,
    pub reference: Option<egui::TextureId>,
    /// The difference view's heat map, and what it measures (egui's image).
    pub difference: Option<(egui::TextureId, Heat)>,
    /// How the app paints yours and the reference's.
    pub paint: PaintPicture,
}

/// How the two pictures are set out in the compare modes that show both whole.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrangement {
    /// Beside each other, their captions on them: a wide viewport (the native window's).
    Across,
    /// One above the other, their captions above them: a narrow panel (the page's), where a
    /// script compares each picture whole.
    Stacked,
}

/// Where the pictures went: each captioned picture by its caption ("yours", "reference"),
/// and the wipe's picture with its line (0 to 1 of the width).
#[derive(Default)]
pub struct Placed {
    pub pictures: Vec<(&'static str, egui::Rect)>,
    pub wipe: Option<(egui::Rect, f32)>,
}

/// The pictures of `textures` as the session's compare mode shows them, at the session's
/// picture size, the pinned pixel marked; the pointer's doings as events.
pub fn pictures(
    ui: &mut egui::Ui,
    session: &Session,
    textures: &Textures,
    arrangement: Arrangement,
    events: &mut Vec<Event>,
) -> Placed {
    let ppp = ui.ctx().pixels_per_point();
    let pixels = session.size();
    let size = egui::vec2(pixels[0] as f32, pixels[1] as f32) / ppp;
    let sense = egui::Sense::click_and_drag();
    let mut placed = Placed::default();
    // Each area shows a whole picture: where a click maps to a pixel.
    let mut areas: Vec<egui::Rect> = Vec::new();
    let mut responses: Vec<egui::Response> = Vec::new();
    let mut captioned = |ui: &mut egui::Ui, texture: Option<egui::TextureId>, caption: &'static str| match texture {
        Some(texture) => {
            if arrangement == Arrangement::Stacked {
                ui.label(caption);
            }
            let (rect, response) = ui.allocate_exact_size(size, sense);
            ui.painter().add((textures.paint)(texture, rect));
            placed.pictures.push((caption, rect));
            areas.push(rect);
            responses.push(response);
        }
        None => {
            ui.label(format!("{caption}: nothing drawn yet"));
        }
    };
    let (student, reference) = (textures.student, textures.reference);
    let mut wipe_moved = false;
    match (session.compare(), student, reference) {
        (CompareMode::Student, ..) => captioned(ui, student, "yours"),
        (CompareMode::Reference, ..) => captioned(ui, reference, "reference"),
        (CompareMode::SideBySide, Some(student), Some(reference)) if arrangement == Arrangement::Across => {
            let (rect, response) = ui.allocate_exact_size(egui::vec2(size.x * 2.0, size.y), sense);
            let halves = side_by_side(ui, rect, student, reference, textures.paint);
            placed.pictures.extend(["yours", "reference"].into_iter().zip(halves));
            areas.extend(halves);
            responses.push(response);
        }
        (CompareMode::SideBySide, ..) => {
            captioned(ui, student, "yours");
            captioned(ui, reference, "reference");
        }
        (CompareMode::Wipe | CompareMode::Difference, None, _) | (_, _, None) => {
            ui.label("This view needs both pictures, and one has not been drawn yet.");
        }
        (CompareMode::Wipe, Some(student), Some(reference)) => {
            let (rect, response) = ui.allocate_exact_size(size, sense);
            let mut split = session.wipe();
            // Dragging near the line moves it; elsewhere it turns the camera.
            if response.dragged()
                && let Some(to) = response.interact_pointer_pos().and_then(|p| wipe_drag(rect, split, p))
            {
                split = to;
                wipe_moved = true;
                events.push(Event::Wipe(to));
            }
            wipe(ui, rect, [student, reference], textures.paint, split);
            placed.wipe = Some((rect, split));
            areas.push(rect);
            responses.push(response);
        }
        (CompareMode::Difference, Some(_), Some(_)) => {
            let (rect, response) = ui.allocate_exact_size(size, sense);
            match textures.difference {
                Some((texture, heat)) => {
                    // The heat map is a texture of egui's own, not a renderer's target:
                    // egui's image shows it on every platform.
                    ui.painter().add(egui_image(texture, rect));
                    match heat {
                        Heat::Flip(mean) => {
                            flip_legend(ui, rect);
                            corner_label(ui, rect, &format!("FLIP difference, mean {mean:.4}"));
                        }
                        Heat::Colour => colour_difference_legend(ui, rect),
                    }
                }
                None => corner_label(ui, rect, "computing the difference..."),
            }
            areas.push(rect);
            responses.push(response);
        }
    }
    for response in responses {
        let response = response.on_hover_text("drag to turn the camera; click to inspect a pixel");
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "the picture"));
        if response.dragged() && !wipe_moved {
            let d = response.drag_delta() * ppp;
            events.push(Event::Turn { dx: f64::from(d.x), dy: f64::from(d.y) });
        }
        // A click (no drag) pins the pixel under the pointer.
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
            && let Some(area) = areas.iter().find(|a| a.contains(pos))
        {
            let at = (pos - area.min) / area.size();
            events.push(Event::Inspect([0, 1].map(|i| ((at[i] * pixels[i] as f32) as u32).min(pixels[i] - 1))));
        }
    }
    if let Some(inspector) = session.inspector() {
        for area in &areas {
            pixel_marker(ui, *area, inspector.pixel, pixels);
        }
    }
    placed
}
