//! The pictures in each compare mode: a caption in a picture's corner, the wipe between the
//! student's picture and the reference's, FLIP's colour bar under a difference picture, and
//! the pixel inspector's marker and panel.

use egui::{Color32, RichText};
use shadelab_render::inspect::Comparison;

/// The whole of a texture, as a painter's UV rectangle.
const WHOLE: egui::Rect = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));

/// `text` in white on a dark band at the top left of `rect`, readable on any picture: a label
/// widget, so that tests and screen readers find it.
pub fn corner_label(ui: &mut egui::Ui, rect: egui::Rect, text: &str) {
    let caption = RichText::new(text).color(Color32::WHITE).background_color(Color32::from_black_alpha(170));
    let at = egui::Rect::from_min_size(rect.left_top() + egui::vec2(6.0, 4.0), egui::vec2(rect.width() - 12.0, 18.0));
    ui.place(at, egui::Label::new(caption).selectable(false));
}

/// How the app paints one of its pictures (yours, the reference's) whole into `rect`, at its
/// size in pixels: egui's image ([`egui_image`]) natively; the page paints its own (a copy is
/// much cheaper than egui's shader on a CPU renderer).
pub type PaintPicture = fn(texture: egui::TextureId, rect: egui::Rect) -> egui::Shape;

/// The whole of `texture` as egui's image in `rect`.
pub fn egui_image(texture: egui::TextureId, rect: egui::Rect) -> egui::Shape {
    egui::Shape::image(texture, rect, WHOLE, Color32::WHITE)
}

/// Two pictures side by side in `rect` (twice a picture's width), yours on the left, with a
/// line between and their captions. Returns each picture's rectangle.
pub fn side_by_side(
    ui: &mut egui::Ui,
    rect: egui::Rect,
    student: egui::TextureId,
    reference: egui::TextureId,
    paint: PaintPicture,
) -> [egui::Rect; 2] {
    let size = egui::vec2(rect.width() / 2.0, rect.height());
    let left = egui::Rect::from_min_size(rect.min, size);
    let right = egui::Rect::from_min_size(left.right_top(), size);
    ui.painter().add(paint(student, left));
    ui.painter().add(paint(reference, right));
    ui.painter().vline(left.right(), rect.y_range(), egui::Stroke::new(2.0, Color32::YELLOW));
    corner_label(ui, left, "yours");
    corner_label(ui, right, "reference");
    [left, right]
}

/// The student's picture left of the line at `split` (0 to 1 of the width) and the
/// reference's right of it, both in place in `rect`: one picture, two codes (each whole
/// picture, clipped to its side).
pub fn wipe(ui: &mut egui::Ui, rect: egui::Rect, pair: [egui::TextureId; 2], paint: PaintPicture, split: f32) {
    let x = rect.left() + rect.width() * split;
    let painter = ui.painter().clone();
    let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.bottom()));
    let right = egui::Rect::from_min_max(egui::pos2(x, rect.top()), rect.max);
    for (texture, side) in pair.into_iter().zip([left, right]) {
        painter.with_clip_rect(painter.clip_rect().intersect(side)).add(paint(texture, rect));
    }
    painter.vline(x, rect.y_range(), egui::Stroke::new(2.0, Color32::YELLOW));
    corner_label(ui, rect, "yours | reference");
}

/// Where a drag at `pointer` puts the wipe's line, when it is near the line at `split` in
/// `rect` (elsewhere a drag means something else, such as turning the camera).
pub fn wipe_drag(rect: egui::Rect, split: f32, pointer: egui::Pos2) -> Option<f32> {
    let x = rect.left() + rect.width() * split;
    ((pointer.x - x).abs() < 12.0).then(|| ((pointer.x - rect.left()) / rect.width()).clamp(0.0, 1.0))
}

/// FLIP's colour scale at the bottom left of the difference picture in `rect`: black no
/// visible difference, yellow the largest.
pub fn flip_legend(ui: &egui::Ui, rect: egui::Rect) {
    heat_legend(ui, rect, "FLIP 0", "1 (most visible)");
}

/// The colour difference's scale, the same colours as FLIP's, for the heat map shown while
/// the camera moves (`metric::colour_difference_heat_map`): black the same colour, yellow
/// black against white.
pub fn colour_difference_legend(ui: &egui::Ui, rect: egui::Rect) {
    heat_legend(ui, rect, "colour difference 0", "1 · FLIP when the camera rests");
}

fn heat_legend(ui: &egui::Ui, rect: egui::Rect, low: &str, high: &str) {
    let painter = ui.painter();
    let bar = egui::Rect::from_min_size(rect.left_bottom() + egui::vec2(8.0, -26.0), egui::vec2(160.0, 10.0));
    const STEPS: usize = 32;
    for i in 0..STEPS {
        let t = i as f32 / (STEPS - 1) as f32;
        let [r, g, b] = shadelab_grade::metric::flip_colour(t);
        let x = bar.left() + bar.width() * i as f32 / STEPS as f32;
        let cell = egui::Rect::from_min_size(
            egui::pos2(x, bar.top()),
            egui::vec2(bar.width() / STEPS as f32 + 0.5, bar.height()),
        );
        painter.rect_filled(cell, 0.0, Color32::from_rgb(r, g, b));
    }
    let font = egui::FontId::proportional(11.0);
    painter.text(bar.left_bottom() + egui::vec2(0.0, 2.0), egui::Align2::LEFT_TOP, low, font.clone(), Color32::WHITE);
    painter.text(bar.right_bottom() + egui::vec2(0.0, 2.0), egui::Align2::RIGHT_TOP, high, font, Color32::WHITE);
}

/// Marks `pixel` of a picture of `size` pixels shown in `area`: a ring with ticks either side.
pub fn pixel_marker(ui: &egui::Ui, area: egui::Rect, pixel: [u32; 2], size: [u32; 2]) {
    let at = egui::vec2((pixel[0] as f32 + 0.5) / size[0] as f32, (pixel[1] as f32 + 0.5) / size[1] as f32);
    let centre = area.min + at * area.size();
    let stroke = egui::Stroke::new(1.5, Color32::from_rgb(0, 220, 255));
    ui.painter().circle_stroke(centre, 6.0, stroke);
    ui.painter().hline(centre.x - 10.0..=centre.x - 4.0, centre.y, stroke);
    ui.painter().hline(centre.x + 4.0..=centre.x + 10.0, centre.y, stroke);
}

/// The pixel inspector's panel: both sides' values at `pixel` in task order (`comparison`,
/// or why there is none, or `None` while they are read), those that differ marked, the
/// first named. Returns its close button.
pub fn inspection(
    ui: &mut egui::Ui,
    pixel: [u32; 2],
    comparison: Option<&Result<Comparison, String>>,
) -> egui::Response {
    let close = ui
        .horizontal(|ui| {
            ui.heading("Pixel inspector");
            ui.button("close")
        })
        .inner;
    ui.label(format!("pixel ({}, {}); click another to move it", pixel[0], pixel[1]));
    match comparison {
        None => {
            ui.label("reading the values…");
        }
        Some(Err(e)) => {
            ui.colored_label(Color32::from_rgb(220, 60, 60), e);
        }
        Some(Ok(comparison)) => {
            let colour = if comparison.first_difference().is_some() || comparison.coverage_differs {
                Color32::from_rgb(220, 60, 60)
            } else {
                Color32::from_rgb(40, 160, 60)
            };
            ui.add(egui::Label::new(RichText::new(comparison.summary()).color(colour).strong()).wrap());
            egui::ScrollArea::vertical().id_salt("inspection").show(ui, |ui| {
                // A value per block: its name, then both sides' values under it, so the panel
                // stays narrow beside the picture.
                for row in &comparison.rows {
                    let name = match row.value.task {
                        Some(task) => format!("{} ({task})", row.value.name),
                        None => row.value.name.to_owned(),
                    };
                    let hover = format!(
                        "{}; compared within {}",
                        row.value.components.join(", "),
                        row.value.quantity.tolerance()
                    );
                    let name = if row.differs { RichText::new(name).strong() } else { RichText::new(name) };
                    ui.add(egui::Label::new(name).wrap()).on_hover_text(hover);
                    let red = Color32::from_rgb(230, 80, 80);
                    for (side, values, marked) in
                        [("yours", row.student, row.differs), ("reference", row.reference, false)]
                    {
                        ui.horizontal(|ui| {
                            ui.add_sized([70.0, 14.0], egui::Label::new(RichText::new(side).small()));
                            let text = RichText::new(row.show(values)).monospace();
                            ui.label(if marked { text.color(red) } else { text });
                        });
                    }
                    ui.add_space(4.0);
                }
            });
        }
    }
    close
}
