//! What the workbench draws: the task panel with instructions and live statuses, the lab's
//! controls, the viewport in the chosen compare mode, the diagnostics and the check result;
//! and the keys of the original lab (fly camera, the lab's switches).

use crate::workbench::{CompareMode, FLY_SPEED, MAX_RENDER_SIZE, ShaderStatus, TIME_RANGE, TaskStatus, Workbench};
use egui::{Color32, Key, RichText};
use shadelab_render::Control;
use shadelab_render::shader::Diagnostic;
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
                    ui.label(format!("{} ({}): {}", v.view, v.output, v.feedback.as_deref().unwrap_or("differs")));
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
            self.dirty |= ui.checkbox(&mut self.msaa, "MSAA 4x").changed();
            for &control in self.lab().spec().controls {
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
        let halves = if self.compare == CompareMode::SideBySide { 2.0 } else { 1.0 };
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
        let [student, reference, diff] = textures;
        let size = egui::vec2(wanted[0] as f32, wanted[1] as f32) / ppp;
        let response = match self.compare {
            CompareMode::Student => {
                ui.add(egui::Image::new(student).fit_to_exact_size(size).sense(egui::Sense::drag()))
            }
            CompareMode::Reference => {
                ui.add(egui::Image::new(reference).fit_to_exact_size(size).sense(egui::Sense::drag()))
            }
            CompareMode::Difference => {
                ui.add(egui::Image::new(diff).fit_to_exact_size(size).sense(egui::Sense::drag()))
            }
            CompareMode::SideBySide => {
                ui.horizontal(|ui| {
                    ui.spacing_mut().item_spacing.x = 0.0;
                    let a = ui.add(egui::Image::new(student).fit_to_exact_size(size).sense(egui::Sense::drag()));
                    let b = ui.add(egui::Image::new(reference).fit_to_exact_size(size).sense(egui::Sense::drag()));
                    a.union(b)
                })
                .inner
            }
            CompareMode::Wipe => {
                let (rect, response) = ui.allocate_exact_size(size, egui::Sense::drag());
                let split = rect.left() + rect.width() * self.wipe;
                let uv_split = self.wipe;
                let painter = ui.painter();
                let left = egui::Rect::from_min_max(rect.min, egui::pos2(split, rect.bottom()));
                let right = egui::Rect::from_min_max(egui::pos2(split, rect.top()), rect.max);
                painter.image(
                    student.id(),
                    left,
                    egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(uv_split, 1.0)),
                    Color32::WHITE,
                );
                painter.image(
                    reference.id(),
                    right,
                    egui::Rect::from_min_max(egui::pos2(uv_split, 0.0), egui::pos2(1.0, 1.0)),
                    Color32::WHITE,
                );
                painter.vline(split, rect.y_range(), egui::Stroke::new(2.0, Color32::YELLOW));
                // Dragging near the line moves it; elsewhere it turns the camera.
                if let Some(pos) = response.interact_pointer_pos()
                    && (pos.x - split).abs() < 12.0
                {
                    self.wipe = ((pos.x - rect.left()) / rect.width()).clamp(0.0, 1.0);
                    return;
                }
                response
            }
        };
        if response.dragged() {
            let d = response.drag_delta() * ppp;
            self.camera.drag(f64::from(d.x), f64::from(d.y));
            self.dirty = true;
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
