//! shadelab's workbench as a web page: a static site a course hosts, with nothing for a
//! student to install. The lab renders on the browser's WebGPU device with the same renderer
//! the native workbench and the grader use; the reference comes from the student bundle's
//! scrambled pack; the student's files are edited in the page and kept in the browser.
//!
//! The workbench's state and UI are the native app's (`shadelab-workbench`,
//! `shadelab-widgets`); this crate is their driver in the page: [`fetch`] (the bundle's
//! files) → [`WebWorkbench`] (the session's effects carried out in the event loop, the
//! editor, the pictures shown from the renderer's own targets with no readback).

mod app;
mod bench;
mod editor;
mod fetch;
mod status;
mod storage;
mod transfer;
mod url;

pub use app::{SETTLE, WebWorkbench};

/// The page's entry point: starts the app on the canvas `shadelab`, fetching the bundle from
/// `bundle/` beside the page.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    use wasm_bindgen::JsCast;
    console_error_panic_hook::set_once();
    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    wasm_bindgen_futures::spawn_local(async {
        let canvas = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("shadelab"))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
            .expect("the page has a canvas with id shadelab");
        let started = eframe::WebRunner::new()
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|cc| Ok(Box::new(WebWorkbench::fetching(cc, "bundle/")))),
            )
            .await;
        if let Err(e) = started {
            log::error!("the workbench did not start: {e:?}");
        }
    });
}
