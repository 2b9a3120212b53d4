//! The views a student can go back to: the open task's public views, as its manifest names
//! them (each shown as it is judged, yours beside the reference's), and the views the student
//! saved here (where the camera stood, the time, the parameters).

use egui::RichText;
use shadelab_workbench::{Event, Session};

/// The section; where each view's link is, by its name, the save button's under `"save"` and
/// the section's header under `"panel"`.
pub fn views(ui: &mut egui::Ui, session: &Session, events: &mut Vec<Event>) -> Vec<(String, egui::Rect)> {
    let mut places = Vec::new();
    let header = egui::CollapsingHeader::new("Views").id_salt("views").show(ui, |ui| {
        ui.label(RichText::new("the task's public views, as Check judges them").small());
        for view in &session.task().task.views.public {
            let link = ui.link(&view.name);
            if link.clicked() {
                events.push(Event::JumpToView(view.name.clone()));
            }
            places.push((view.name.clone(), link.rect));
        }
        ui.label(RichText::new("yours: the camera, the time and the parameters").small());
        for (i, view) in session.saved_views().enumerate() {
            let link = ui.link(&view.name);
            if link.clicked() {
                events.push(Event::RestoreView(i));
            }
            places.push((view.name.clone(), link.rect));
        }
        let save = ui.button("Save this view");
        if save.clicked() {
            events.push(Event::SaveView);
        }
        places.push(("save".to_owned(), save.rect));
    });
    places.push(("panel".to_owned(), header.header_response.rect));
    places
}
