//! The shared window with an editor of the app's own (the page's), driven with egui_kittest
//! and no GPU: what a student does right after typing in the editor still works.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab_grade::manifest::load_tasks;
use shadelab_render::{CompareMode, workspace_root};
use shadelab_widgets::{Shell, Textures, Window};
use shadelab_workbench::{Event, Files, Session};

/// A shell with the page's editor over the lab's handout files, and no pictures.
struct Editing {
    files: Files,
}

impl Shell for Editing {
    fn textures(&self) -> Textures {
        Textures { student: None, reference: None, difference: None, paint: shadelab_widgets::egui_image }
    }

    fn instructions(&self, _path: &str) -> Result<String, String> {
        Ok(String::new())
    }

    fn has_editor(&self) -> bool {
        true
    }

    fn editor(&mut self, ui: &mut egui::Ui, session: &Session) {
        shadelab_widgets::files_editor(ui, session, &mut self.files);
    }
}

struct App {
    session: Session,
    window: Window,
    shell: Editing,
}

#[test]
fn the_parameters_open_with_a_click_right_after_typing_in_the_editor() {
    let root = workspace_root();
    let tasks = load_tasks(&root.join("tasks")).unwrap();
    let session = Session::new(tasks, Some("envmap-3.2"), CompareMode::SideBySide).unwrap();
    let lab = session.lab();
    let files = (lab.files().iter())
        .map(|name| ((*name).to_owned(), std::fs::read_to_string(root.join("shaders").join(lab.name()).join(name))))
        .map(|(name, text)| (name, text.unwrap()))
        .collect();
    let app = App { session, window: Window::default(), shell: Editing { files: Files::new(lab, files) } };
    let mut harness = Harness::builder().with_size(egui::vec2(1400.0, 820.0)).build_ui_state(
        |ui, app: &mut App| {
            let mut events: Vec<Event> = Vec::new();
            app.window.show(ui, &app.session, &mut app.shell, &mut events);
            app.session.handle_all(events);
        },
        app,
    );
    harness.run_steps(4);
    let text = "the text of envmap.wgsl";
    harness.get_by_label(text).click();
    harness.run_steps(2);
    harness.get_by_label(text).type_text("// a note\n");
    harness.run_steps(2);
    assert!(harness.state().shell.files.iter().any(|(_, text)| text.contains("// a note")), "typed into the file");
    harness.get_by_label("Parameters").click();
    harness.run_steps(4);
    assert!(
        harness.query_by_label("Reset to the lab's values").is_some(),
        "a click on the panel's header opens it while the editor has the keyboard"
    );
}
