//! A screenshot of the window as it is on screen, saved as a PNG whose name says what it
//! shows: the task, the time and the value of each of the lab's parameters.

use egui::RichText;
use shadelab_workbench::Session;
use std::sync::{Arc, Mutex};

/// A screenshot's file name and the window's picture, once the platform has painted it (after
/// the frame that asked).
type Arrived = Arc<Mutex<Option<(String, Arc<egui::ColorImage>)>>>;

/// The screenshot on its way, and what became of the last one.
#[derive(Default)]
pub struct Screenshots {
    arrived: Arrived,
    notice: Option<String>,
}

impl Screenshots {
    /// The button, and where the last screenshot went.
    pub fn button(&mut self, ui: &mut egui::Ui, session: &Session) -> egui::Rect {
        let button =
            ui.button("Save a screenshot").on_hover_text("the window as it is, as a PNG named by its settings");
        if button.clicked() {
            let (name, slot, ctx) = (file_name(session), Arc::clone(&self.arrived), ui.ctx().clone());
            let callback = egui::ScreenshotCallback::new(move |image| {
                if let Ok(mut slot) = slot.lock() {
                    *slot = Some((name, image));
                }
                ctx.request_repaint();
            });
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Screenshot(callback));
        }
        if let Some(notice) = &self.notice {
            ui.label(RichText::new(notice).small());
        }
        button.rect
    }

    /// Saves a screenshot that has arrived with `save` (the app's: a file, a download), which
    /// says where it went.
    pub fn save_arrived(&mut self, save: impl FnOnce(&str, &[u8]) -> Result<String, String>) {
        let Some((name, image)) = self.arrived.lock().ok().and_then(|mut slot| slot.take()) else { return };
        self.notice = Some(match png(&image).and_then(|png| save(&name, &png)) {
            Ok(place) => format!("saved {place}"),
            Err(e) => format!("the screenshot was not saved: {e}"),
        });
    }
}

/// `shadelab-<task>-t<time>-<parameter>=<value>….png`, each of the open lab's parameters at
/// the value the pictures are drawn with.
pub fn file_name(session: &Session) -> String {
    let mut name = format!("shadelab-{}-t{:.2}", session.task().task.id, session.time());
    for &parameter in session.lab().parameters() {
        if let Some(value) = session.parameter(parameter) {
            name += &format!("-{}={value}", parameter.name());
        }
    }
    name + ".png"
}

fn png(image: &egui::ColorImage) -> Result<Vec<u8>, String> {
    let [width, height] = image.size.map(|s| s as u32);
    let bytes = image.pixels.iter().flat_map(|p| p.to_srgba_unmultiplied()).collect();
    let picture = image::RgbaImage::from_raw(width, height, bytes).ok_or("the window's picture has no pixels")?;
    let mut png = std::io::Cursor::new(Vec::new());
    picture.write_to(&mut png, image::ImageFormat::Png).map_err(|e| e.to_string())?;
    Ok(png.into_inner())
}
