//! The parameters panel: each number of the scene the lab lists (its description's
//! `parameters`), as a slider or a row of steps, with the range the lab's tasks accept marked
//! under it, and a reset to the scene's own values. A change draws both pictures anew with it.

use egui::{Color32, RichText};
use shadelab_render::{Parameter, Range};
use shadelab_workbench::{Event, Session};

const ACCEPTED: Color32 = Color32::from_rgb(40, 160, 60);
const OUTSIDE: Color32 = Color32::from_rgb(210, 60, 60);

/// The panel, for a lab that lists parameters; where each control is, by parameter name (each
/// step's under `name=value`), the reset button's under `"reset"` and the header's under
/// `"panel"`.
/// What `below` draws comes under the reset button, inside the panel (the measurement).
pub fn parameters(
    ui: &mut egui::Ui,
    session: &Session,
    events: &mut Vec<Event>,
    below: impl FnOnce(&mut egui::Ui, &mut Vec<Event>) -> Vec<(String, egui::Rect)>,
) -> Vec<(String, egui::Rect)> {
    let mut places = Vec::new();
    let listed = session.lab().parameters();
    if listed.is_empty() {
        return places;
    }
    let header = egui::CollapsingHeader::new("Parameters").id_salt("parameters").show(ui, |ui| {
        ui.label(RichText::new("both pictures are drawn with these; Check judges the tasks' own scenes").small());
        for &parameter in listed {
            let Some(value) = session.parameter(parameter) else { continue };
            let accepted = accepted(session, parameter);
            let outside = accepted.is_some_and(|(from, to)| !(from..=to).contains(&value));
            let label =
                RichText::new(parameter.label()).color(if outside { OUTSIDE } else { ui.visuals().text_color() });
            let place = match parameter.range() {
                Range::Continuous { min, max, logarithmic } => {
                    let mut chosen = value;
                    let slider = egui::Slider::new(&mut chosen, min..=max)
                        .text(label)
                        .logarithmic(logarithmic)
                        .smallest_positive(min)
                        .max_decimals(6);
                    let response = ui.add(slider);
                    if response.changed() {
                        events.push(Event::Tune(parameter, chosen));
                    }
                    if let Some(range) = accepted {
                        accepted_band(ui, parameter.range(), range, value);
                    }
                    response.rect
                }
                Range::Steps(steps) => {
                    ui.label(label);
                    ui.horizontal_wrapped(|ui| {
                        for &step in steps {
                            let text = parameter.step_label(step).map_or_else(|| format!("{step}"), str::to_owned);
                            let button = ui.selectable_label(step == value, text);
                            if button.clicked() && step != value {
                                events.push(Event::Tune(parameter, step));
                            }
                            places.push((format!("{}={step}", parameter.name()), button.rect));
                        }
                    })
                    .response
                    .rect
                }
            };
            if let Some((from, to)) = accepted {
                let text = format!("the tasks accept {from} to {to}");
                ui.label(RichText::new(text).small().color(if outside { OUTSIDE } else { ACCEPTED }));
            }
            places.push((parameter.name().to_owned(), place));
        }
        let reset = ui.add_enabled(session.tuned(), egui::Button::new("Reset to the lab's values"));
        if reset.clicked() {
            events.push(Event::ResetParameters);
        }
        places.push(("reset".to_owned(), reset.rect));
        places.extend(below(ui, events));
    });
    places.push(("panel".to_owned(), header.header_response.rect));
    places
}

/// The widest range of `parameter` that a task of the open lab accepts, if one does.
fn accepted(session: &Session, parameter: Parameter) -> Option<(f64, f64)> {
    let lab = session.lab();
    let ranges = session.tasks().iter().filter(|t| t.lab() == lab).flat_map(|t| &t.task.accepts);
    ranges.filter(|a| a.parameter == parameter).map(|a| (a.from, a.to)).reduce(|(a, b), (c, d)| (a.min(c), b.max(d)))
}

/// A bar as wide as a slider under it: the range, the accepted part in green, and a tick at
/// `value`, on the slider's own scale.
fn accepted_band(ui: &mut egui::Ui, range: Range, (from, to): (f64, f64), value: f64) {
    let Range::Continuous { min, max, logarithmic } = range else { return };
    let at = |v: f64| {
        let v = v.clamp(min, max);
        if logarithmic { (v / min).ln() / (max / min).ln() } else { (v - min) / (max - min) }
    };
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.spacing().slider_width, 6.0), egui::Sense::hover());
    let x = |v: f64| rect.left() + rect.width() * at(v) as f32;
    let painter = ui.painter();
    painter.rect_filled(rect, 2.0, ui.visuals().widgets.inactive.bg_fill);
    let band = egui::Rect::from_x_y_ranges(x(from)..=x(to), rect.y_range());
    painter.rect_filled(band, 2.0, ACCEPTED);
    let tick = egui::Rect::from_center_size(egui::pos2(x(value), rect.center().y), egui::vec2(2.0, 10.0));
    painter.rect_filled(tick, 0.0, ui.visuals().strong_text_color());
}
