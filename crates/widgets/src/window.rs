//! The whole workbench window, laid out once for both apps: the toolbar above, the tasks with
//! Check and the instructions on the left, the diagnostics below, and the pictures with the
//! inspector. What only one app has comes from its [`Shell`]: the page's labs, Download and
//! Upload and its editor; the native readouts and "open in the editor".

use crate::compare::{Arrangement, Placed, Textures, pictures};
use crate::panels::{Toolbar, check_section, diagnostics, task_list, toolbar, view_legend};
use crate::pictures::inspection;
use shadelab_render::shader::Diagnostic;
use shadelab_workbench::{Event, Session};

/// What an app adds to the shared window, and what the window shows from it. Only
/// [`Shell::textures`] and [`Shell::instructions`] are required: an app adds what it has.
pub trait Shell {
    /// The pictures' textures, each once it has one.
    fn textures(&self) -> Textures;

    /// The text of the open task's instructions file (`path` as its manifest names it,
    /// relative to `tasks/`); asked when a task opens.
    fn instructions(&self, path: &str) -> Result<String, String>;

    /// Whether the app edits the student's files itself (the page). Then its editor takes
    /// the centre and the pictures stand one above the other in a panel on the right;
    /// otherwise the pictures fill the centre, beside each other.
    fn has_editor(&self) -> bool {
        false
    }

    /// The editor, in the centre, when [`Shell::has_editor`].
    fn editor(&mut self, _ui: &mut egui::Ui, _session: &Session) {}

    /// The largest picture the app renders, in pixels: the pictures beside each other fill
    /// the centre up to it. Kept small for a renderer on the CPU.
    fn largest_picture(&self) -> [u32; 2] {
        [720, 540]
    }

    /// Above the task list, under the labs (the page: Download and Upload).
    fn above_tasks(&mut self, _ui: &mut egui::Ui, _session: &Session, _events: &mut Vec<Event>) {}

    /// Below Check (the page: how far the live verdicts are, and links to the task's
    /// functions in its editor).
    fn below_check(&mut self, _ui: &mut egui::Ui, _session: &Session) {}

    /// Under the toolbar (natively: the frame's and the reload's time).
    fn readouts(&mut self, _ui: &mut egui::Ui, _session: &Session) {}

    /// What the app has to say above the diagnostics (the page: a lost device, code that
    /// stalled the browser). `false` hides the diagnostics, which then say nothing true.
    fn notices(&mut self, _ui: &mut egui::Ui) -> bool {
        true
    }

    /// What the app offers beside a diagnostic (natively: open it in the student's editor).
    fn beside_diagnostic(&mut self, _ui: &mut egui::Ui, _diagnostic: &Diagnostic) {}

    /// Keeps a screenshot of the window (a PNG named `name`); where it went (natively a file
    /// beside the student's folder, in the page a download).
    fn save_screenshot(&mut self, _name: &str, _png: &[u8]) -> Result<String, String> {
        Err("this app keeps no screenshots".into())
    }
}

/// Sets up `ctx` as the window needs it (once, at the window's first frame).
///
/// A click is a press and a release that did not move far, however long apart. egui times a
/// press by the frames it is seen in and takes one held longer than `max_click_duration` for
/// a long press, which is no click; but one of the page's frames can take seconds (on WebGL2
/// building a pipeline blocks the browser's thread, and the live verdicts build many), so a
/// press seen before such a frame and its release seen after it would be lost. Nothing here
/// needs a long press: the window has no context menus.
fn set_up(ctx: &egui::Context) {
    ctx.options_mut(|o| o.input_options.max_click_duration = f64::INFINITY);
}

/// Where the window put the controls a script drives (the page publishes them).
#[derive(Default)]
pub struct Layout {
    /// Each lab's button, by name.
    pub labs: Vec<(String, egui::Rect)>,
    /// Each task's row, by task id.
    pub tasks: Vec<(String, egui::Rect)>,
    pub check: Option<egui::Rect>,
    /// The parameters panel's controls, by parameter name (and its header and reset button).
    pub parameters: Vec<(String, egui::Rect)>,
    /// The views' links by name, and the save button.
    pub views: Vec<(String, egui::Rect)>,
    pub toolbar: Toolbar,
    pub pictures: Placed,
    pub inspector_close: Option<egui::Rect>,
    /// The shapes each of the window's panels painted, in the order they were painted.
    pub panels: Vec<PanelShapes>,
}

/// The shapes one of the window's panels painted, so that an app may paint a panel that did
/// not change from a copy (the page does: on a CPU renderer egui's text is most of a frame).
#[derive(Clone, Debug, PartialEq)]
pub struct PanelShapes {
    /// The layer they are in.
    pub layer: egui::LayerId,
    /// Their places in the layer's list, one after another.
    pub shapes: std::ops::Range<usize>,
    /// The panel's rect: its shapes lie inside it (egui clips them to it, and nudges its
    /// separator line inside), and no other panel's do.
    pub rect: egui::Rect,
}

/// Shows one panel (`show` calls its `show`) and notes the shapes it painted in `panels`.
pub fn noted_panel<R>(
    ui: &mut egui::Ui,
    panels: &mut Vec<PanelShapes>,
    show: impl FnOnce(&mut egui::Ui) -> egui::InnerResponse<R>,
) -> R {
    let layer = ui.layer_id();
    let next = |ui: &egui::Ui| ui.ctx().graphics(|g| g.get(layer).map_or(0, |list| list.next_idx().0));
    let start = next(ui);
    let shown = show(ui);
    panels.push(PanelShapes { layer, shapes: start..next(ui), rect: shown.response.rect });
    shown.inner
}

/// The window's own state between frames.
#[derive(Default)]
pub struct Window {
    markdown: egui_commonmark::CommonMarkCache,
    /// The open task's id and its instructions with how it is judged, read when it opened.
    instructions: Option<(String, String)>,
    measured: crate::Measured,
    screenshots: crate::Screenshots,
    /// Whether egui's context is set up for the window ([`set_up`]).
    set_up: bool,
}

impl Window {
    /// Draws the window from `session`, with what `shell` adds; what the student did goes
    /// into `events` (the lab's keys included).
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        session: &Session,
        shell: &mut dyn Shell,
        events: &mut Vec<Event>,
    ) -> Layout {
        if !std::mem::replace(&mut self.set_up, true) {
            set_up(ui.ctx());
        }
        let mut layout = Layout::default();
        self.screenshots.save_arrived(|name, png| shell.save_screenshot(name, png));
        events.extend(crate::lab_keys(ui.ctx(), session));
        // The toolbar across the whole window, in one row where it fits.
        noted_panel(ui, &mut layout.panels, |ui| {
            egui::Panel::top("controls").show(ui, |ui| {
                layout.toolbar = toolbar(ui, session, events);
                shell.readouts(ui, session);
            })
        });
        noted_panel(ui, &mut layout.panels, |ui| {
            egui::Panel::left("tasks").resizable(true).default_size(300.0).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    layout.labs = crate::lab_list(ui, session, events);
                    shell.above_tasks(ui, session, events);
                    layout.tasks = task_list(ui, session, events);
                    // Check above the instructions, so long instructions never push it out of sight.
                    ui.separator();
                    layout.check = Some(check_section(ui, session, events));
                    shell.below_check(ui, session);
                    ui.separator();
                    layout.parameters =
                        crate::parameters(ui, session, events, |ui, events| self.measured.show(ui, session, events));
                    layout.views = crate::views(ui, session, events);
                    let screenshot = self.screenshots.button(ui, session);
                    layout.views.push(("screenshot".to_owned(), screenshot));
                    ui.separator();
                    self.read_instructions(session, shell);
                    let text = self.instructions.as_ref().map_or("", |(_, text)| text.as_str());
                    egui_commonmark::CommonMarkViewer::new().show(ui, &mut self.markdown, text);
                });
            })
        });
        let textures = shell.textures();
        if shell.has_editor() {
            let width = session.size()[0] as f32 + 16.0;
            noted_panel(ui, &mut layout.panels, |ui| {
                egui::Panel::right("pictures").resizable(true).default_size(width).show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        // The inspector above the pictures, in a band of its own, so that its
                        // close button stays in sight in the narrow panel.
                        if session.inspector().is_some() {
                            let band = egui::vec2(ui.available_width(), 260.0);
                            ui.allocate_ui(band, |ui| layout.inspector_close = inspector(ui, session, events));
                            ui.separator();
                        }
                        layout.pictures = pictures(ui, session, &textures, Arrangement::Stacked, events);
                    });
                })
            });
            // The diagnostics under the editor they point into, where they never push the
            // pictures out of their panel.
            noted_panel(ui, &mut layout.panels, |ui| {
                egui::CentralPanel::default().show(ui, |ui| {
                    diagnostics_panel(ui, session, shell);
                    shell.editor(ui, session);
                })
            });
        } else {
            noted_panel(ui, &mut layout.panels, |ui| diagnostics_panel(ui, session, shell));
            if session.inspector().is_some() {
                noted_panel(ui, &mut layout.panels, |ui| {
                    egui::Panel::right("inspector")
                        .resizable(true)
                        .default_size(360.0)
                        .size_range(280.0..=560.0)
                        .show(ui, |ui| layout.inspector_close = inspector(ui, session, events))
                });
            }
            noted_panel(ui, &mut layout.panels, |ui| {
                egui::CentralPanel::default().show(ui, |ui| {
                    let wanted = fitting(ui, session, shell.largest_picture());
                    if session.size() != wanted {
                        events.push(Event::Resize(wanted));
                    }
                    if textures.student.is_none() && textures.reference.is_none() {
                        ui.centered_and_justified(|ui| ui.label("rendering…"));
                    } else {
                        layout.pictures = pictures(ui, session, &textures, Arrangement::Across, events);
                    }
                })
            });
        }
        layout
    }

    /// The open task's instructions and how it is judged, read once each time a task opens.
    fn read_instructions(&mut self, session: &Session, shell: &dyn Shell) {
        let task = session.task();
        if self.instructions.as_ref().is_none_or(|(id, _)| *id != task.task.id) {
            let path = &task.task.instructions;
            let text = shell.instructions(path).unwrap_or_else(|e| format!("cannot read {path}: {e}"));
            self.instructions = Some((task.task.id.clone(), format!("{text}\n\n{}", task.judging())));
        }
    }
}

/// What the view's colours mean, the app's notices, what stalled or was recovered, the
/// shaders' status and their diagnostics, in a panel at the bottom of `ui`. (The legend here
/// rather than under the toolbar: there it would take height from the pictures.)
fn diagnostics_panel(ui: &mut egui::Ui, session: &Session, shell: &mut dyn Shell) -> egui::InnerResponse<()> {
    egui::Panel::bottom("diagnostics").resizable(true).show(ui, |ui| {
        view_legend(ui, session);
        if shell.notices(ui) {
            diagnostics(ui, session, |ui, d| shell.beside_diagnostic(ui, d));
        }
    })
}

/// The inspector of the pinned pixel; its close button's place.
fn inspector(ui: &mut egui::Ui, session: &Session, events: &mut Vec<Event>) -> Option<egui::Rect> {
    let inspector = session.inspector()?;
    let close = inspection(ui, inspector.pixel, inspector.comparison.as_ref());
    if close.clicked() {
        events.push(Event::CloseInspector);
    }
    Some(close.rect)
}

/// The picture size that fills what is left of the centre, in pixels (each picture half of
/// it where two stand beside each other), at most `largest`.
fn fitting(ui: &egui::Ui, session: &Session, largest: [u32; 2]) -> [u32; 2] {
    let available = ui.available_size() * ui.ctx().pixels_per_point();
    let across = session.compare().pictures_across() as f32;
    [((available.x / across) as u32).clamp(16, largest[0]), (available.y as u32).clamp(16, largest[1])]
}
