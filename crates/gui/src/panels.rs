//! The native window: the shared UI's panels (`shadelab-widgets`) around the viewport, the
//! native readouts, and "open" beside each diagnostic, which starts the student's editor.

use crate::workbench::{MAX_RENDER_SIZE, Workbench};
use crate::worker::Measure;
use shadelab_render::shader::Diagnostic;
use shadelab_widgets as widgets;
use shadelab_workbench::{Event, ShaderStatus};

impl Workbench {
    /// The whole window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.update(&ctx);
        let mut events = widgets::lab_keys(&ctx, &self.session);
        events.push(Event::Tick(f64::from(ctx.input(|i| i.stable_dt))));

        egui::Panel::left("tasks").resizable(true).default_size(300.0).show(ui, |ui| {
            widgets::task_list(ui, &self.session, &mut events);
            // Check above the instructions, so a long task list or long instructions never
            // push it out of sight.
            ui.separator();
            widgets::check_section(ui, &self.session, &mut events);
            ui.separator();
            self.read_instructions();
            let (markdown, instructions) = (&mut self.markdown, &self.instructions.1);
            egui::ScrollArea::vertical().show(ui, |ui| {
                egui_commonmark::CommonMarkViewer::new().show(ui, markdown, instructions);
            });
        });
        egui::Panel::top("controls").show(ui, |ui| {
            widgets::toolbar(ui, &self.session, &mut events, |_, _| {});
            widgets::view_legend(ui, &self.session);
            self.readouts(ui);
        });
        egui::Panel::bottom("diagnostics").show(ui, |ui| {
            widgets::diagnostics(ui, &self.session, |ui, d| {
                if ui.button("open").on_hover_text("open in $EDITOR (or copy file:line)").clicked() {
                    open_in_editor(ui.ctx(), d);
                }
            });
        });
        if let Some(inspector) = self.session.inspector() {
            egui::Panel::right("inspector").resizable(true).default_size(360.0).size_range(280.0..=560.0).show(
                ui,
                |ui| {
                    if widgets::inspection(ui, inspector.pixel, inspector.comparison.as_ref()).clicked() {
                        events.push(Event::CloseInspector);
                    }
                },
            );
        }
        egui::CentralPanel::default().show(ui, |ui| self.viewport(ui, &mut events));

        if self.session.handle_all(events) {
            ctx.request_repaint();
        }
        self.carry_out(&ctx);
    }

    /// The frame's time, the FLIP mean, the last compile's time and the shaders' folder.
    fn readouts(&self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if !self.readouts {
                return;
            }
            if let Some(f) = &self.last_frame {
                ui.label(format!("frame {:.1} ms", f.student_time.as_secs_f64() * 1e3));
            }
            if let Some(mean) = self.session.flip_mean() {
                ui.label(format!("FLIP mean vs reference {mean:.4}"));
            }
            if let ShaderStatus::Good { reload } = self.session.shaders()
                && !reload.is_zero()
            {
                ui.label(format!("reload {:.1} ms", reload.as_secs_f64() * 1e3));
            }
            ui.label(format!("shaders: {}", self.options.shaders.join(self.session.lab().name()).display()));
        });
    }

    /// The pictures at the viewport's size (each half of it side by side), capped for a CPU
    /// renderer.
    fn viewport(&mut self, ui: &mut egui::Ui, events: &mut Vec<Event>) {
        let available = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let halves = self.session.compare().pictures_across() as f32;
        let wanted = [
            ((available.x / halves * ppp) as u32).clamp(16, MAX_RENDER_SIZE[0]),
            ((available.y * ppp) as u32).clamp(16, MAX_RENDER_SIZE[1]),
        ];
        if self.session.size() != wanted {
            events.push(Event::Resize(wanted));
        }
        let Some([student, reference, diff]) = &self.textures else {
            ui.centered_and_justified(|ui| ui.label("rendering…"));
            return;
        };
        let heat = self.heat_map.map(|measure| match measure {
            Measure::Flip { mean } => widgets::Heat::Flip(mean),
            Measure::Colour => widgets::Heat::Colour,
        });
        let textures = widgets::Textures {
            student: Some(student.id()),
            reference: Some(reference.id()),
            difference: heat.map(|heat| (diff.id(), heat)),
        };
        widgets::pictures(ui, &self.session, &textures, widgets::Arrangement::Across, events);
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
