//! What the workbench draws: the task panel with instructions and live statuses, the lab's
//! controls, the viewport in the chosen compare mode, the diagnostics and the check result;
//! and the keys of the original lab (fly camera, the lab's switches).

use crate::workbench::{FLY_SPEED, MAX_RENDER_SIZE, ShaderStatus, TIME_RANGE, TaskStatus, Workbench};
use crate::worker::Measure;
use egui::{Color32, Key, RichText};
use shadelab_render::CompareMode;
use shadelab_render::shader::Diagnostic;
use shadelab_render::{Control, SHADOW_TERM_DONT_CARE, View};
use shadelab_widgets as widgets;
use std::time::Duration;

impl TaskStatus {
    fn badge(self) -> (&'static str, Color32) {
        match self {
            TaskStatus::Checking => ("...", Color32::GRAY),
            TaskStatus::CompileError => ("error", Color32::from_rgb(230, 140, 0)),
            TaskStatus::Failing => ("fail", Color32::from_rgb(210, 60, 60)),
            TaskStatus::Passing => ("pass", Color32::from_rgb(40, 170, 70)),
            TaskStatus::TooSlow => ("slow", Color32::from_rgb(230, 140, 0)),
        }
    }
}

impl Workbench {
    fn keyboard(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let controls = self.lab().spec().controls;
        let (dt, keys, toggled) = ctx.input(|i| {
            let held = |k| i.key_down(k);
            let axis = |plus, minus| f64::from(u8::from(held(plus))) - f64::from(u8::from(held(minus)));
            let pressed = [Key::R, Key::Space].map(|k| i.key_pressed(k));
            let toggled: Vec<Control> = controls
                .iter()
                .copied()
                .filter(|c| c.key().and_then(Key::from_name).is_some_and(|k| i.key_pressed(k)))
                .collect();
            (
                f64::from(i.stable_dt).min(0.1),
                (axis(Key::W, Key::S), axis(Key::D, Key::A), axis(Key::E, Key::Q), pressed),
                toggled,
            )
        });
        let (forward, right, up, [r, space]) = keys;
        if forward != 0.0 || right != 0.0 || up != 0.0 {
            self.camera.fly(forward * FLY_SPEED * dt, right * FLY_SPEED * dt, up * FLY_SPEED * dt);
            self.dirty = true;
            ctx.request_repaint();
        }
        for control in toggled {
            self.toggle(control);
        }
        if r {
            self.camera.reset();
            self.dirty = true;
        }
        if space {
            self.playing = !self.playing;
        }
    }

    /// The whole window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.receive(&ctx);
        self.watchdog();
        self.keyboard(&ctx);
        if self.playing {
            self.time = (self.time + f64::from(ctx.input(|i| i.stable_dt).min(0.1))) % TIME_RANGE;
            self.dirty = true;
        }

        egui::Panel::left("tasks").resizable(true).default_size(300.0).show(ui, |ui| self.task_panel(ui));
        egui::Panel::top("controls").show(ui, |ui| self.controls(ui));
        egui::Panel::bottom("diagnostics").show(ui, |ui| self.diagnostics_panel(ui));
        if self.inspector.is_some() {
            egui::Panel::right("inspector")
                .resizable(true)
                .default_size(360.0)
                .size_range(280.0..=560.0)
                .show(ui, |ui| self.inspector_panel(ui));
        }
        egui::CentralPanel::default().show(ui, |ui| self.viewport(ui));

        if self.dirty && !self.in_flight {
            self.request_frame();
        }
        if self.playing || self.in_flight {
            ctx.request_repaint();
        }
        if self.worker.busy().is_some() || self.checker.busy().is_some() {
            // Keep the watchdog looking while a worker is busy.
            ctx.request_repaint_after(Duration::from_millis(250));
        }
    }

    fn task_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Tasks");
        let mut clicked = None;
        for (i, t) in self.tasks.iter().enumerate() {
            ui.horizontal(|ui| {
                let (text, colour) = self.task_status.get(&t.task.id).map_or(("", Color32::GRAY), |s| s.badge());
                ui.label(RichText::new(format!("{text:>5}")).monospace().color(colour));
                if ui.selectable_label(i == self.selected, format!("{} {}", t.task.id, t.task.title)).clicked() {
                    clicked = Some(i);
                }
            });
        }
        if let Some(i) = clicked
            && i != self.selected
        {
            self.select(i);
        }
        // Check above the instructions, so a long task list or long instructions never push it
        // out of sight.
        ui.separator();
        self.check_section(ui);
        ui.separator();
        egui::ScrollArea::vertical().show(ui, |ui| {
            egui_commonmark::CommonMarkViewer::new().show(ui, &mut self.markdown, &self.instructions);
        });
    }

    fn check_section(&mut self, ui: &mut egui::Ui) {
        let button = ui.add_enabled(!self.checking, egui::Button::new("Check (public views)"));
        if button.clicked() {
            self.start_check();
        }
        if self.checking {
            ui.label("checking…");
        }
        let mut jump = None;
        match &self.check {
            Some(Ok(report)) => {
                let (text, colour) = if report.passed {
                    ("PASS", Color32::from_rgb(40, 160, 60))
                } else {
                    ("FAIL", Color32::from_rgb(200, 50, 50))
                };
                ui.label(RichText::new(format!("{text} — score {:.2}", report.score)).color(colour).strong());
                for e in report.error.iter().chain(&report.diagnostics) {
                    ui.label(RichText::new(e).monospace());
                }
                for v in report.views.iter().filter(|v| !v.isolated.passed) {
                    let text = format!("{} ({}): {}", v.view, v.output, v.feedback.as_deref().unwrap_or("differs"));
                    if ui.link(text).on_hover_text("show this view, yours beside the reference's").clicked() {
                        jump = Some(v.view.clone());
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
        if let Some(view) = jump {
            self.jump_to_view(&view);
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            for mode in CompareMode::ALL {
                if ui.selectable_label(self.compare == mode, mode.label()).clicked() {
                    self.set_compare(mode);
                }
            }
            ui.separator();
            if ui.button(if self.playing { "Pause" } else { "Play" }).clicked() {
                self.playing = !self.playing;
            }
            if ui.add(egui::Slider::new(&mut self.time, 0.0..=TIME_RANGE).text("t (s)")).changed() {
                self.dirty = true;
            }
            ui.separator();
            let views = self.views();
            if views.len() > 1 {
                ui.label("view:");
                for view in views {
                    let shows = self.lab().shows(view).unwrap_or("the lab's picture");
                    if ui.selectable_label(self.switches.view == view, view.label()).on_hover_text(shows).clicked() {
                        self.show_view(view);
                    }
                }
                ui.separator();
            }
            self.dirty |= ui.checkbox(&mut self.msaa, "MSAA 4x").changed();
            for &control in self.lab().spec().controls.iter().filter(|c| **c != Control::DepthMap) {
                let mut on = self.is_on(control);
                if ui.checkbox(&mut on, control.label()).changed() {
                    self.toggle(control);
                }
            }
        });
        ui.horizontal(|ui| {
            if !self.readouts {
                return;
            }
            if let Some(f) = &self.last_frame {
                ui.label(format!("frame {:.1} ms", f.student_time.as_secs_f64() * 1e3));
            }
            if let Some(mean) = self.flip_mean() {
                ui.label(format!("FLIP mean vs reference {mean:.4}"));
            }
            if let ShaderStatus::Good { reload } = &self.status
                && !reload.is_zero()
            {
                ui.label(format!("reload {:.1} ms", reload.as_secs_f64() * 1e3));
            }
            ui.label(format!("shaders: {}", self.options.shaders.join(self.lab().name()).display()));
        });
        if self.switches.view == View::ShadowTerm {
            let [r, g, b] = SHADOW_TERM_DONT_CARE.map(|c| (c * 255.0) as u8);
            ui.horizontal_wrapped(|ui| {
                ui.label("shadow term: white lit, black in shadow, grey a PCF edge;");
                ui.colored_label(Color32::from_rgb(r, g, b), "blue");
                ui.label("where the surface faces away from the light: not judged, since the coefficient cannot change the picture there (nor is the background)");
            });
        }
        if let Some(notice) = &self.notice {
            ui.colored_label(Color32::from_rgb(200, 120, 0), notice);
        }
    }

    fn diagnostics_panel(&mut self, ui: &mut egui::Ui) {
        for message in [&self.stalled, &self.recovered].into_iter().flatten() {
            ui.colored_label(Color32::from_rgb(230, 140, 0), RichText::new(message).strong());
        }
        match &self.status {
            ShaderStatus::Broken(diagnostics) => {
                ui.colored_label(
                    Color32::from_rgb(220, 60, 60),
                    RichText::new("Your shader has errors: showing the last good shader").strong(),
                );
                egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
                    for d in diagnostics.clone() {
                        ui.horizontal(|ui| {
                            if ui.button("open").on_hover_text("open in $EDITOR (or copy file:line)").clicked() {
                                open_in_editor(ui.ctx(), &d);
                            }
                            ui.label(RichText::new(d.to_string()).monospace());
                        });
                        ui.label(RichText::new(&d.rendered).monospace());
                    }
                });
            }
            ShaderStatus::Loading => {
                ui.label("compiling shaders…");
            }
            ShaderStatus::Good { .. } => {
                ui.label(RichText::new("Shaders compile").color(Color32::from_rgb(40, 160, 60)));
            }
        }
    }

    fn viewport(&mut self, ui: &mut egui::Ui) {
        let available = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let halves = self.compare.pictures_across() as f32;
        let wanted = [
            ((available.x / halves * ppp) as u32).clamp(16, MAX_RENDER_SIZE[0]),
            ((available.y * ppp) as u32).clamp(16, MAX_RENDER_SIZE[1]),
        ];
        if self.render_size != wanted {
            self.render_size = wanted;
            self.dirty = true;
        }
        let Some(textures) = &self.textures else {
            ui.centered_and_justified(|ui| ui.label("rendering…"));
            return;
        };
        let [student, reference, diff] = textures.clone();
        let size = egui::vec2(wanted[0] as f32, wanted[1] as f32) / ppp;
        let sense = egui::Sense::click_and_drag();
        // Each area shows a whole picture of the render's size: where a click maps to a pixel.
        let mut areas: Vec<egui::Rect> = Vec::new();
        let response = match self.compare {
            CompareMode::Student | CompareMode::Reference | CompareMode::Difference => {
                let (rect, response) = ui.allocate_exact_size(size, sense);
                let texture = match self.compare {
                    CompareMode::Student => &student,
                    CompareMode::Reference => &reference,
                    _ => &diff,
                };
                widgets::picture(ui, rect, texture.id());
                areas.push(rect);
                if self.compare == CompareMode::Difference {
                    match self.heat_map {
                        Some(Measure::Colour) => widgets::colour_difference_legend(ui, rect),
                        _ => widgets::flip_legend(ui, rect),
                    }
                }
                response
            }
            CompareMode::SideBySide => {
                let (rect, response) = ui.allocate_exact_size(egui::vec2(size.x * 2.0, size.y), sense);
                areas.extend(widgets::side_by_side(ui, rect, student.id(), reference.id()));
                response
            }
            CompareMode::Wipe => {
                let (rect, response) = ui.allocate_exact_size(size, sense);
                widgets::wipe(ui, rect, student.id(), reference.id(), self.wipe);
                areas.push(rect);
                // Dragging near the line moves it; elsewhere it turns the camera.
                if response.dragged()
                    && let Some(split) =
                        response.interact_pointer_pos().and_then(|p| widgets::wipe_drag(rect, self.wipe, p))
                {
                    self.wipe = split;
                    return;
                }
                response
            }
        };
        let response = response.on_hover_text("drag to turn the camera; click to inspect a pixel");
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "the picture"));
        if response.dragged() {
            let d = response.drag_delta() * ppp;
            self.camera.drag(f64::from(d.x), f64::from(d.y));
            self.dirty = true;
        }
        // A click (no drag) inspects the pixel under the pointer.
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
            && let Some(area) = areas.iter().find(|a| a.contains(pos))
        {
            let at = (pos - area.min) / area.size();
            let pixel = [
                ((at.x * wanted[0] as f32) as u32).min(wanted[0] - 1),
                ((at.y * wanted[1] as f32) as u32).min(wanted[1] - 1),
            ];
            self.inspect(pixel);
        }
        if let Some(inspector) = &self.inspector {
            for area in &areas {
                widgets::pixel_marker(ui, *area, inspector.pixel, wanted);
            }
        }
    }

    /// The pixel inspector's panel: both sides' values at the pinned pixel, in task order,
    /// those that differ marked, the first named.
    pub(crate) fn inspector_panel(&mut self, ui: &mut egui::Ui) {
        let Some(inspector) = &self.inspector else { return };
        if widgets::inspection(ui, inspector.pixel, inspector.comparison.as_ref()).clicked() {
            self.close_inspector();
        }
    }
}

/// Opens the file at the line in `$VISUAL`/`$EDITOR` (`vim +12 file`, `code -g file:12:3`), or
/// copies `file:line:col` to the clipboard when no editor is set.
fn open_in_editor(ctx: &egui::Context, d: &Diagnostic) {
    let location = format!("{}:{}:{}", d.path.display(), d.line, d.column);
    let editor = std::env::var("VISUAL").or_else(|_| std::env::var("EDITOR")).ok().filter(|e| !e.trim().is_empty());
    let Some(editor) = editor else {
        ctx.copy_text(location);
        return;
    };
    let mut parts = editor.split_whitespace();
    let program = parts.next().unwrap_or_default().to_owned();
    let mut command = std::process::Command::new(&program);
    command.args(parts);
    if program.ends_with("code") || program.ends_with("codium") {
        command.arg("-g").arg(&location);
    } else {
        command.arg(format!("+{}", d.line)).arg(&d.path);
    }
    if let Err(e) = command.spawn() {
        log::warn!("cannot start {editor}: {e}");
        ctx.copy_text(location);
    }
}
