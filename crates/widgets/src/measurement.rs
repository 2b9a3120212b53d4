//! "How wrong, at what cost": the pictures on screen measured against their lab's truth
//! (exact visibility for shadows, the picture supersampled for a texture), each side's error
//! with its frame's time, where yours is wrong marked on a copy of the picture, and both sides
//! as points on the sweep's chart of error against time (every configuration the sweep
//! measured, its Pareto front drawn).

use egui::{Color32, RichText};
use shadelab_workbench::{Event, Measurement, Session, Truth};

/// A lab's sweep as committed (`shadelab-sweep` writes them): its lab, its CSV, the column of
/// the error the workbench measures, and what that error is.
struct Sweep {
    lab: &'static str,
    csv: &'static str,
    error: &'static str,
    caption: &'static str,
}

const SWEEPS: [Sweep; 2] = [
    Sweep {
        lab: "shadow",
        csv: include_str!("../../../docs/sweeps/shadow.csv"),
        error: "visibility_rmse",
        caption: "visibility RMSE against frame time: the sweep's shadow maps, its front",
    },
    Sweep {
        lab: "envmap",
        csv: include_str!("../../../docs/sweeps/cubemap.csv"),
        error: "rmse",
        caption: "luminance RMSE against frame time: the sweep's cube-face sizes, its front",
    },
];

const YOURS: Color32 = Color32::from_rgb(240, 150, 30);
const REFERENCE: Color32 = Color32::from_rgb(40, 160, 60);

/// The measurement's state between frames: the marks' texture, for the frame they are of.
#[derive(Default)]
pub struct Measured {
    marks: Option<(u64, egui::TextureHandle)>,
}

impl Measured {
    /// The switch and, while measuring, the figures, the marks and the chart; where the switch
    /// is (named `measure`), if there is one.
    pub fn show(&mut self, ui: &mut egui::Ui, session: &Session, events: &mut Vec<Event>) -> Vec<(String, egui::Rect)> {
        let Some(truth) = Truth::of(session.lab()) else { return Vec::new() };
        let mut on = session.measuring();
        let (label, how) = match truth {
            Truth::Visibility => ("How wrong: against exact visibility", "a ray from every pixel to the light"),
            Truth::Supersampled => (
                "How wrong: against 16 samples a pixel",
                "your picture's luminance against the same picture at 4 x 4 samples a pixel, the \
                 texture at its full size, trilinear",
            ),
        };
        let switch = ui.checkbox(&mut on, label).on_hover_text(format!("{how}, as the sweep measures"));
        if switch.changed() {
            events.push(Event::Measure(on));
        }
        let place = vec![("measure".to_owned(), switch.rect)];
        if !session.measuring() {
            return place;
        }
        match session.measurement() {
            None => {
                ui.label("measuring…");
            }
            Some((_, Err(e), _)) => {
                ui.label(RichText::new(e).small().color(Color32::from_rgb(210, 60, 60)));
            }
            Some((frame, Ok(m), current)) => {
                if !current {
                    ui.label(RichText::new("of the picture before; measuring this one…").small());
                }
                figures(ui, m);
                self.marks(ui, frame, m);
                chart(ui, session.lab().name(), m);
            }
        }
        place
    }

    /// Your picture's wrong pixels in their colours.
    fn marks(&mut self, ui: &mut egui::Ui, frame: u64, m: &Measurement) {
        if self.marks.as_ref().is_none_or(|(shown, _)| *shown != frame) {
            let size = [m.marks.width() as usize, m.marks.height() as usize];
            let image = egui::ColorImage::from_rgba_unmultiplied(size, m.marks.as_raw());
            self.marks = Some((frame, ui.ctx().load_texture("measured marks", image, egui::TextureOptions::NEAREST)));
        }
        let Some((_, texture)) = &self.marks else { return };
        let legend = match m.shadow() {
            Some(_) => "where yours is wrong: acne red, missing shadow blue",
            None => "where yours is wrong: the redder, the larger the error",
        };
        ui.label(RichText::new(legend).small());
        // Small beside the pictures (at most 200 x 150): where the marks lie, not each pixel.
        let [w, h] = texture.size().map(|s| s as f32);
        let scale = (ui.available_width().min(200.0) / w).min(150.0 / h);
        let size = egui::vec2(w, h) * scale;
        let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
        ui.painter().rect_filled(rect, 0.0, Color32::from_gray(235));
        ui.painter().image(
            texture.id(),
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            Color32::WHITE,
        );
    }
}

/// Each side's figures.
fn figures(ui: &mut egui::Ui, m: &Measurement) {
    let sides = [("yours", YOURS), ("reference", REFERENCE)];
    let rmse = m.rmse();
    egui::Grid::new("measured figures").striped(true).show(ui, |ui| {
        let headings: &[&str] = match m.shadow() {
            Some(_) => &["", "acne", "missing", "RMSE", "frame"],
            None => &["", "RMSE", "frame"],
        };
        for heading in headings {
            ui.label(RichText::new(*heading).small().strong());
        }
        ui.end_row();
        for (side, (name, colour)) in sides.into_iter().enumerate() {
            ui.label(RichText::new(name).color(colour));
            if let Some(shadow) = m.shadow() {
                ui.label(format!("{:.2}%", shadow[side].acne_share() * 100.0));
                ui.label(format!("{:.2}%", shadow[side].missing_share() * 100.0));
            }
            ui.label(format!("{:.4}", rmse[side]));
            ui.label(m.frame_ms.map_or_else(|| "not timed".to_owned(), |ms| format!("{:.1} ms", ms[side])));
            ui.end_row();
        }
    });
}

/// The sweep's configurations as (milliseconds, error): its CSV's `median_render_ms` and its
/// error column.
fn sweep_points(sweep: &Sweep) -> Vec<(f64, f64)> {
    let mut lines = sweep.csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let column = |name| header.iter().position(|h| *h == name);
    let (Some(ms), Some(error)) = (column("median_render_ms"), column(sweep.error)) else { return Vec::new() };
    lines
        .filter_map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            Some((fields.get(ms)?.parse().ok()?, fields.get(error)?.parse().ok()?))
        })
        .collect()
}

/// Error against time: the lab's sweep's points in grey, its front as a line (a lab without a
/// sweep has none), yours and the reference's on top, each a line across where its frame was
/// not timed (RMSE on a logarithmic axis: the configurations span two decades).
fn chart(ui: &mut egui::Ui, lab: &str, m: &Measurement) {
    let sweep = SWEEPS.iter().find(|s| s.lab == lab);
    let points = sweep.map(sweep_points).unwrap_or_default();
    let [yours, reference] = m.rmse();
    let [yours_ms, reference_ms] = m.frame_ms.unwrap_or([0.0; 2]);
    let ours = [(yours_ms, yours), (reference_ms, reference)];
    let all = points.iter().chain(&ours);
    let x_max = all.clone().map(|p| p.0).fold(1.0, f64::max) * 1.1;
    let (y_min, y_max) = all.map(|p| p.1.max(1e-4)).fold((f64::INFINITY, 0.0_f64), |(a, b), y| (a.min(y), b.max(y)));
    let (y_min, y_max) = ((y_min * 0.8).log10(), (y_max * 1.25).log10());
    let caption = sweep.map_or("RMSE against frame time (this lab has no sweep)", |s| s.caption);
    ui.label(RichText::new(caption).small());
    if m.frame_ms.is_none() {
        ui.label(RichText::new("frames not timed here: yours and the reference's errors as lines across").small());
    }
    let size = egui::vec2(ui.available_width().min(320.0), 120.0);
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
    let to_screen = |(x, y): (f64, f64)| {
        let ty = (y.max(1e-4).log10() - y_min) / (y_max - y_min);
        egui::pos2(rect.left() + rect.width() * (x / x_max) as f32, rect.bottom() - rect.height() * ty as f32)
    };
    let painter = ui.painter_at(rect);
    painter.rect_stroke(rect, 0.0, egui::Stroke::new(1.0, Color32::GRAY), egui::StrokeKind::Inside);
    for &p in &points {
        painter.circle_filled(to_screen(p), 2.0, Color32::from_gray(150));
    }
    let front: Vec<egui::Pos2> =
        shadelab_render::math::pareto_front(&points).into_iter().map(|i| to_screen(points[i])).collect();
    painter.add(egui::Shape::line(front, egui::Stroke::new(1.5, Color32::from_gray(90))));
    match m.frame_ms {
        Some(_) => {
            painter.circle_stroke(to_screen(ours[1]), 5.0, egui::Stroke::new(2.0, REFERENCE));
            painter.circle_filled(to_screen(ours[0]), 4.0, YOURS);
        }
        None => {
            for ((_, error), colour) in ours.into_iter().zip([YOURS, REFERENCE]).rev() {
                let y = to_screen((0.0, error)).y;
                painter.hline(rect.x_range(), y, egui::Stroke::new(2.0, colour));
            }
        }
    }
    let axes = format!("0–{x_max:.0} ms; RMSE {:.4}–{:.3}", 10f64.powf(y_min), 10f64.powf(y_max));
    response.on_hover_text(format!(
        "{axes}. The sweep's frames at its own picture size in a release build; yours at the workbench's"
    ));
}
