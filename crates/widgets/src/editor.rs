//! A WGSL editor for an app that edits the student's files itself (the page; natively the
//! student's own editor does): the file's text with line numbers, the lines the compiler's
//! diagnostics point at marked, and where the task functions are, for links that scroll there.

use egui::text::{LayoutJob, TextFormat};
use egui::{Color32, FontId, TextBuffer};
use shadelab_workbench::{Files, Session, ShaderStatus};
use std::path::Path;

/// Where a line of the file is marked.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// 1-based, as the diagnostics count.
    pub line: usize,
    pub message: String,
}

/// The marks of the session's diagnostics that point into the file at `path` (named as the
/// diagnostics name it, `shaders/<lab>/<file>`).
pub fn marks(session: &Session, path: &Path) -> Vec<Mark> {
    let ShaderStatus::Broken(diagnostics) = session.shaders() else { return Vec::new() };
    diagnostics
        .iter()
        .filter(|d| d.path == path)
        .map(|d| Mark { line: d.line as usize, message: d.message.clone() })
        .collect()
}

/// What the editor did this frame.
pub struct Edited {
    pub changed: bool,
    /// Where the text shows on screen (the part of it inside the scroll area).
    pub rect: egui::Rect,
}

/// The 1-based lines where `fn NAME` is declared in `text`, for each name of `functions` the
/// text declares.
pub fn function_lines(text: &str, functions: &[String]) -> Vec<(String, usize)> {
    let mut found = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let Some(rest) = line.trim_start().strip_prefix("fn ") else { continue };
        let name: String = rest.trim_start().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        if functions.contains(&name) {
            found.push((name, i + 1));
        }
    }
    found
}

/// What the files' editor did this frame, and where its parts are.
pub struct FilesEdited {
    /// The text changed: [`Files::edited`] was called (the caller keeps the open file).
    pub changed: bool,
    /// Each file's tab, by name.
    pub tabs: Vec<(String, egui::Rect)>,
    /// Where the open file's text shows.
    pub rect: egui::Rect,
}

/// The lab's files as tabs, and the open one in the code editor with the session's
/// diagnostics marked on their lines.
pub fn files_editor(ui: &mut egui::Ui, session: &Session, files: &mut Files) -> FilesEdited {
    let mut tabs = Vec::new();
    let mut chosen = None;
    ui.horizontal(|ui| {
        for (i, (name, _)) in files.iter().enumerate() {
            let tab = ui.selectable_label(files.open() == i, name);
            if tab.clicked() {
                chosen = Some(i);
            }
            tabs.push((name.to_owned(), tab.rect));
        }
    });
    if let Some(i) = chosen {
        files.open_at(i);
    }
    let marks = marks(session, &files.open_path());
    let scroll_to = files.take_scroll();
    let (name, text) = files.open_file();
    let edited = code_editor(ui, name, text, &marks, scroll_to);
    if edited.changed {
        files.edited();
    }
    FilesEdited { changed: edited.changed, tabs, rect: edited.rect }
}

/// The open task's functions in the open file, as links that scroll the editor to them.
pub fn function_links(ui: &mut egui::Ui, session: &Session, files: &mut Files) {
    let (_, text) = files.open_file();
    for (function, line) in function_lines(text, &session.task().task.functions) {
        if ui.link(format!("fn {function}  (line {line})")).clicked() {
            files.scroll_to(line);
        }
    }
}

/// Shows `text`, the file `name`, for editing, with `marks` on their lines; `scroll_to` (a
/// 1-based line) is brought into view this frame.
///
/// Each file has its own editor state (cursor, selection, scroll): one state shared by all
/// kept the longer file's cursor past the shorter one's end, and the shorter file's editor then
/// took no focus.
pub fn code_editor(
    ui: &mut egui::Ui,
    name: &str,
    text: &mut String,
    marks: &[Mark],
    scroll_to: Option<usize>,
) -> Edited {
    let font = FontId::monospace(13.0);
    let row = ui.fonts_mut(|f| f.row_height(&font));
    let marked: std::collections::BTreeSet<usize> = marks.iter().map(|m| m.line).collect();
    let mut edited = Edited { changed: false, rect: egui::Rect::NOTHING };
    let mut scroll = egui::ScrollArea::both().id_salt(("editor", name)).auto_shrink([false; 2]);
    if let Some(line) = scroll_to {
        scroll = scroll.vertical_scroll_offset(row * line.saturating_sub(4) as f32);
    }
    scroll.show(ui, |ui| {
        ui.horizontal_top(|ui| {
            // The line numbers are laid out once the text edit has taken this frame's keys, so
            // that they count the lines it shows: laid out before, a key that adds a line
            // changed the editor again in the next frame (which the page then draws anew).
            let line_numbers = |text: &str| {
                let lines = text.lines().count().max(1) + usize::from(text.ends_with('\n'));
                let mut job = LayoutJob::default();
                for n in 1..=lines {
                    let colour = if marked.contains(&n) { Color32::from_rgb(230, 90, 80) } else { Color32::GRAY };
                    job.append(&format!("{n:>4}\n"), 0.0, TextFormat::simple(font.clone(), colour));
                }
                job
            };
            let width = ui.fonts_mut(|f| f.layout_job(line_numbers(text)).size().x);
            let (gutter, _) = ui.allocate_exact_size(egui::vec2(width, row), egui::Sense::hover());
            let mut layouter = |ui: &egui::Ui, buffer: &dyn TextBuffer, wrap_width: f32| {
                let mut job = LayoutJob::default();
                for (i, line) in buffer.as_str().split_inclusive('\n').enumerate() {
                    let mut format = TextFormat::simple(font.clone(), ui.visuals().text_color());
                    if marked.contains(&(i + 1)) {
                        format.background = Color32::from_rgba_unmultiplied(200, 60, 50, 70);
                    }
                    job.append(line, 0.0, format);
                }
                // No wrapping: a wrapped line would push the line numbers out of step.
                let _ = wrap_width;
                job.wrap.max_width = f32::INFINITY;
                ui.fonts_mut(|f| f.layout_job(job))
            };
            let response = ui.add(
                egui::TextEdit::multiline(text)
                    .id_salt(("wgsl", name))
                    .code_editor()
                    .desired_rows(40)
                    .lock_focus(true)
                    .layouter(&mut layouter),
            );
            // Named by its file, for a screen reader (and a test) to tell it from the tabs.
            response.widget_info(|| {
                egui::WidgetInfo::labeled(egui::Role::MultilineTextInput, true, format!("the text of {name}"))
            });
            let numbers = ui.fonts_mut(|f| f.layout_job(line_numbers(text)));
            ui.painter().galley(gutter.min, numbers, Color32::GRAY);
            edited.changed = response.changed();
            // What shows of it: scrolled, the text's rectangle reaches past the scroll area.
            edited.rect = response.rect.intersect(ui.clip_rect());
        });
    });
    edited
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One frame of `code_editor` on `text` with `events`: what it painted, and what it did.
    fn frame(
        ctx: &egui::Context,
        text: &mut String,
        events: Vec<egui::Event>,
    ) -> (Vec<egui::epaint::ClippedShape>, Edited) {
        let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(640.0, 480.0));
        let input = egui::RawInput { screen_rect: Some(screen), events, ..Default::default() };
        let mut edited = None;
        let mut output = ctx.run_ui(input, |ui| {
            egui::CentralPanel::default().show(ui, |ui| edited = Some(code_editor(ui, "shadow.wgsl", text, &[], None)));
        });
        // Nothing paints here.
        output.textures_delta.clear();
        (output.shapes, edited.expect("the editor was shown"))
    }

    #[test]
    fn a_key_that_adds_a_line_shows_its_number_in_the_frame_of_the_key() {
        let ctx = egui::Context::default();
        // The cursor would blink: a change between frames of its own.
        ctx.all_styles_mut(|style| style.visuals.text_cursor.blink = false);
        let mut text = "fn a() {}\nfn b() {}".to_owned();
        let mut editor = egui::Rect::NOTHING;
        for _ in 0..3 {
            editor = frame(&ctx, &mut text, Vec::new()).1.rect;
        }
        let at = editor.center();
        let click = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Default::default(),
        };
        frame(&ctx, &mut text, vec![egui::Event::PointerMoved(at), click(true), click(false)]);
        // The pointer gone, and the scroll bar's fade at its hover over.
        frame(&ctx, &mut text, vec![egui::Event::PointerGone]);
        for _ in 0..30 {
            frame(&ctx, &mut text, Vec::new());
        }
        let (keyed, edited) = frame(&ctx, &mut text, vec![egui::Event::Paste("\nfn c() {}\n".to_owned())]);
        assert!(edited.changed && text.lines().count() >= 3, "the paste reached the text: {text:?}");
        let (after, _) = frame(&ctx, &mut text, Vec::new());
        assert!(
            keyed == after,
            "the editor painted at the key differs from the frame after it (the line numbers of the text before the key?)"
        );
    }

    #[test]
    fn task_functions_are_found_at_their_lines() {
        let text = "// a\nfn helper() {}\n\nfn  shadow_coefficient(x: f32) -> f32 {\n  return x;\n}\n";
        let found = function_lines(text, &["shadow_coefficient".to_owned(), "missing".to_owned()]);
        assert_eq!(found, vec![("shadow_coefficient".to_owned(), 4)]);
    }
}
