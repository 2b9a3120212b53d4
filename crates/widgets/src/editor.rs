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
            let lines = text.lines().count().max(1) + usize::from(text.ends_with('\n'));
            let numbers: String = (1..=lines).map(|n| format!("{n:>4}\n")).collect();
            let mut numbers_job = LayoutJob::default();
            for (i, number) in numbers.lines().enumerate() {
                let colour = if marked.contains(&(i + 1)) { Color32::from_rgb(230, 90, 80) } else { Color32::GRAY };
                numbers_job.append(&format!("{number}\n"), 0.0, TextFormat::simple(font.clone(), colour));
            }
            ui.label(numbers_job);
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

    #[test]
    fn task_functions_are_found_at_their_lines() {
        let text = "// a\nfn helper() {}\n\nfn  shadow_coefficient(x: f32) -> f32 {\n  return x;\n}\n";
        let found = function_lines(text, &["shadow_coefficient".to_owned(), "missing".to_owned()]);
        assert_eq!(found, vec![("shadow_coefficient".to_owned(), 4)]);
    }
}
