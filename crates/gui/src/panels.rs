//! The native window: the shared window (`shadelab-widgets`) with the native readouts, the
//! instructions read from the checkout, and "open" beside each diagnostic, which starts the
//! student's editor.

use crate::workbench::{MAX_RENDER_SIZE, Workbench};
use shadelab_render::shader::Diagnostic;
use shadelab_widgets as widgets;
use shadelab_workbench::{Event, Session, ShaderStatus};
use std::path::Path;
use std::time::Duration;

impl Workbench {
    /// The whole window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.update(&ctx);
        let mut events = vec![Event::Tick(f64::from(ctx.input(|i| i.stable_dt)))];
        let mut shell = Native {
            textures: &self.textures,
            frame_time: self.last_frame.as_ref().map(|f| f.pictures.student_time),
            readouts: self.readouts,
            root: &self.options.root,
            shaders: &self.options.shaders,
        };
        self.window.show(ui, &self.session, &mut shell, &mut events);
        if self.session.handle_all(events) {
            ctx.request_repaint();
        }
        self.carry_out(&ctx);
    }
}

/// What the native window adds to the shared one: the readouts, the instructions from the
/// checkout, "open" beside each diagnostic.
struct Native<'a> {
    textures: &'a widgets::ReadBack,
    /// How long the student's picture on screen took.
    frame_time: Option<Duration>,
    readouts: bool,
    root: &'a Path,
    shaders: &'a Path,
}

impl widgets::Shell for Native<'_> {
    fn textures(&self) -> widgets::Textures {
        self.textures.textures()
    }

    fn instructions(&self, path: &str) -> Result<String, String> {
        std::fs::read_to_string(self.root.join("tasks").join(path)).map_err(|e| e.to_string())
    }

    fn largest_picture(&self) -> [u32; 2] {
        MAX_RENDER_SIZE
    }

    /// The frame's time, the FLIP mean, the last compile's time and the shaders' folder.
    fn readouts(&mut self, ui: &mut egui::Ui, session: &Session) {
        ui.horizontal(|ui| {
            if !self.readouts {
                return;
            }
            if let Some(time) = self.frame_time {
                ui.label(format!("frame {:.1} ms", time.as_secs_f64() * 1e3));
            }
            if let Some(mean) = session.flip_mean() {
                ui.label(format!("FLIP mean vs reference {mean:.4}"));
            }
            if let ShaderStatus::Good { reload } = session.shaders()
                && !reload.is_zero()
            {
                ui.label(format!("reload {:.1} ms", reload.as_secs_f64() * 1e3));
            }
            ui.label(format!("shaders: {}", self.shaders.join(session.lab().name()).display()));
        });
    }

    /// Beside the student's folder (`shaders/`'s parent).
    fn save_screenshot(&mut self, name: &str, png: &[u8]) -> Result<String, String> {
        let path = self.shaders.parent().unwrap_or(Path::new(".")).join(name);
        std::fs::write(&path, png).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(path.display().to_string())
    }

    fn beside_diagnostic(&mut self, ui: &mut egui::Ui, d: &Diagnostic) {
        if ui.button("open").on_hover_text("open in $EDITOR (or copy file:line)").clicked() {
            open_in_editor(ui.ctx(), d);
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
