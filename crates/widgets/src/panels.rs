//! The panels around the pictures: the task list with each task's live verdict, Check with
//! its report and jumps, the toolbar (compare modes, the animation, the lab's views and
//! switches), and the shaders' status with their diagnostics.

use egui::{Color32, RichText};
use shadelab_render::shader::Diagnostic;
use shadelab_render::{CompareMode, Control, SHADOW_TERM_DONT_CARE, View};
use shadelab_workbench::{Check, Event, Session, ShaderStatus, TIME_RANGE, TaskStatus};

const GREEN: Color32 = Color32::from_rgb(40, 160, 60);
const RED: Color32 = Color32::from_rgb(210, 60, 60);
const ORANGE: Color32 = Color32::from_rgb(230, 140, 0);

fn badge(status: TaskStatus) -> (&'static str, Color32) {
    match status {
        TaskStatus::Checking => ("...", Color32::GRAY),
        TaskStatus::CompileError => ("error", ORANGE),
        TaskStatus::Failing => ("fail", RED),
        TaskStatus::Passing => ("pass", GREEN),
        TaskStatus::TooSlow => ("slow", ORANGE),
    }
}

/// Where the toolbar's buttons are, by label: for scripts that drive the page, which cannot
/// see into the canvas.
#[derive(Default)]
pub struct Toolbar {
    pub compare: Vec<(String, egui::Rect)>,
    pub views: Vec<(String, egui::Rect)>,
}

/// The labs, the open one selected; a click opens a lab's first task. Returns each lab's
/// button, by name.
pub fn lab_list(ui: &mut egui::Ui, session: &Session, events: &mut Vec<Event>) -> Vec<(String, egui::Rect)> {
    ui.horizontal_wrapped(|ui| {
        ui.strong("shadelab");
        let mut buttons = Vec::new();
        for lab in session.labs() {
            let button = ui.selectable_label(session.lab() == lab, lab.name());
            if button.clicked() {
                events.push(Event::SelectLab(lab));
            }
            buttons.push((lab.name().to_owned(), button.rect));
        }
        buttons
    })
    .inner
}

/// Every task, its live verdict (graded on its public views after each compile) before it;
/// a click opens it. Returns each task's row, by task id.
pub fn task_list(ui: &mut egui::Ui, session: &Session, events: &mut Vec<Event>) -> Vec<(String, egui::Rect)> {
    ui.heading("Tasks");
    let mut rows = Vec::new();
    for t in session.tasks() {
        let id = &t.task.id;
        ui.horizontal(|ui| {
            let (text, colour) = session.live(id).map_or(("", Color32::GRAY), badge);
            ui.label(RichText::new(format!("{text:>5}")).monospace().color(colour))
                .on_hover_text("this task on its public views, after your last compile");
            let open = *id == session.task().task.id;
            let row = ui.selectable_label(open, format!("{id} {}", t.task.title));
            if row.clicked() && !open {
                events.push(Event::Select(id.clone()));
            }
            rows.push((id.clone(), row.rect));
        });
    }
    rows
}

/// Check: the open task on its public views, with the hint the pictures give; its report
/// lists each failing view as a link that shows that view beside the reference's. Returns
/// the button's place.
pub fn check_section(ui: &mut egui::Ui, session: &Session, events: &mut Vec<Event>) -> egui::Rect {
    let running = matches!(session.check(), Check::Running { .. });
    let button = ui.horizontal(|ui| {
        // Never disabled: egui's focus stays on a clicked button that is disabled, and a text
        // field then takes no keys.
        let button = ui
            .button("Check this task (public views)")
            .on_hover_text("the open task judged as the grader judges it on the views you can see, with a hint");
        if button.clicked() && !running {
            events.push(Event::Check);
        }
        if running {
            ui.label("checking…");
        }
        button.rect
    });
    match session.report() {
        Some(Ok(report)) => {
            let (text, colour) = if report.passed { ("PASS", GREEN) } else { ("FAIL", RED) };
            let (passed, views) = report.views_passing(None);
            ui.label(
                RichText::new(format!("{text} — score {:.2}, {passed} of {views} views pass", report.score))
                    .color(colour)
                    .strong(),
            );
            for e in report.error.iter().chain(&report.diagnostics) {
                ui.label(RichText::new(e).monospace());
            }
            for v in report.views.iter().filter(|v| !v.isolated.passed) {
                let text = format!("{} ({}): {}", v.view, v.output, v.feedback.as_deref().unwrap_or("differs"));
                if ui.link(text).on_hover_text("show this view, yours beside the reference's").clicked() {
                    events.push(Event::JumpToView(v.view.clone()));
                }
            }
            for line in report.hint_lines() {
                ui.label(RichText::new(line).italics());
            }
        }
        Some(Err(e)) => {
            ui.colored_label(Color32::RED, e);
        }
        None => {}
    }
    button.inner
}

/// The compare modes, the animation, the lab's views, MSAA and the lab's switches; under
/// them the session's notice.
pub fn toolbar(ui: &mut egui::Ui, session: &Session, events: &mut Vec<Event>) -> Toolbar {
    let mut places = Toolbar::default();
    ui.horizontal_wrapped(|ui| {
        for mode in CompareMode::ALL {
            let button = ui.selectable_label(session.compare() == mode, mode.label());
            if button.clicked() {
                events.push(Event::Compare(mode));
            }
            places.compare.push((mode.label().to_owned(), button.rect));
        }
        ui.separator();
        if ui.button(if session.playing() { "Pause" } else { "Play" }).clicked() {
            events.push(Event::TogglePlay);
        }
        let mut time = session.time();
        if ui.add(egui::Slider::new(&mut time, 0.0..=TIME_RANGE).text("t (s)")).changed() {
            events.push(Event::Time(time));
        }
        ui.separator();
        let views = session.views();
        if views.len() > 1 {
            ui.label("view:");
            for view in views {
                let shows = session.lab().shows(view).unwrap_or("the lab's picture");
                let shown = session.switches().view == view;
                let button = ui.selectable_label(shown, view.label()).on_hover_text(shows);
                if button.clicked() && !shown {
                    events.push(Event::ShowView(view));
                }
                places.views.push((view.label().to_owned(), button.rect));
            }
            ui.separator();
        }
        let mut msaa = session.msaa();
        if ui.checkbox(&mut msaa, "MSAA 4x").changed() {
            events.push(Event::Msaa(msaa));
        }
        // The depth map is a view above.
        for &control in session.lab().spec().controls.iter().filter(|c| **c != Control::DepthMap) {
            let mut on = session.switches().is_on(control);
            if ui.checkbox(&mut on, control.label()).changed() {
                events.push(Event::Toggle(control));
            }
        }
    });
    if let Some(notice) = session.notice() {
        ui.colored_label(Color32::from_rgb(200, 120, 0), notice);
    }
    places
}

/// What the colours of the view shown mean, where that needs saying (the shadow term's).
pub fn view_legend(ui: &mut egui::Ui, session: &Session) {
    if session.switches().view == View::ShadowTerm {
        let [r, g, b] = SHADOW_TERM_DONT_CARE.map(|c| (c * 255.0) as u8);
        ui.horizontal_wrapped(|ui| {
            ui.label("shadow term: white lit, black in shadow, grey a PCF edge;");
            ui.colored_label(Color32::from_rgb(r, g, b), "blue");
            ui.label("where the surface faces away from the light: not judged, since the coefficient cannot change the picture there (nor is the background)");
        });
    }
}

/// One line on the shaders: compiling, compiling cleanly, or broken (the last good shaders
/// drawing meanwhile).
pub fn shader_status_line(ui: &mut egui::Ui, session: &Session) {
    match session.shaders() {
        ShaderStatus::Broken(_) => {
            ui.colored_label(
                Color32::from_rgb(220, 60, 60),
                RichText::new("Your shader has errors: showing the last good shader").strong(),
            );
        }
        ShaderStatus::Loading => {
            ui.label("compiling shaders…");
        }
        ShaderStatus::Good { .. } => {
            ui.label(RichText::new("Shaders compile").color(GREEN));
        }
    }
}

/// What stalled or was recovered, the shaders' status, and each diagnostic at its line, with
/// what the app offers beside it (`beside`: natively, opening the file in the editor).
pub fn diagnostics(ui: &mut egui::Ui, session: &Session, mut beside: impl FnMut(&mut egui::Ui, &Diagnostic)) {
    for message in [session.stalled(), session.recovered()].into_iter().flatten() {
        ui.colored_label(ORANGE, RichText::new(message).strong());
    }
    shader_status_line(ui, session);
    if let ShaderStatus::Broken(diagnostics) = session.shaders() {
        egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
            for d in diagnostics {
                ui.horizontal(|ui| {
                    beside(ui, d);
                    ui.label(RichText::new(d.to_string()).monospace());
                });
                ui.label(RichText::new(&d.rendered).monospace());
            }
        });
    }
}
