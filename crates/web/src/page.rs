//! The page around the canvas: its notices in index.html, for what the canvas cannot show
//! because it has no device to draw with (a lost one, or none at all).

use eframe::egui_wgpu::wgpu;

/// Shows the page's notice of a lost device (`#device-lost`, with its Reload button) once
/// `device` is lost: the canvas is drawn on that device, so nothing drawn in it could say so.
pub fn on_device_lost(device: &wgpu::Device) {
    #[cfg(target_arch = "wasm32")]
    device.set_device_lost_callback(|reason, message| notice("device-lost", &format!("({reason:?}: {message})")));
    #[cfg(not(target_arch = "wasm32"))]
    let _ = device;
}

/// Shows the page's notice that the workbench cannot start here (`#cannot-start`), with why.
#[cfg(target_arch = "wasm32")]
pub fn cannot_start(why: &str) {
    notice("cannot-start", why);
}

/// Unhides the page's element `id`, its `.why` saying `why`.
#[cfg(target_arch = "wasm32")]
fn notice(id: &str, why: &str) {
    let Some(notice) = web_sys::window().and_then(|w| w.document()).and_then(|d| d.get_element_by_id(id)) else {
        return;
    };
    if let Some(text) = notice.query_selector(".why").ok().flatten() {
        text.set_text_content(Some(why));
    }
    let _ = notice.remove_attribute("hidden");
}
