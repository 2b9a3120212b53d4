//! shadelab's workbench as a web page: a static site a course hosts, with nothing for a
//! student to install. The lab renders on the browser's WebGPU (or WebGL2) device with the same renderer
//! the native workbench and the grader use; the reference comes from the student bundle's
//! scrambled pack; the student's files are edited in the page and kept in the browser.
//!
//! The workbench's state and UI are the native app's (`shadelab-workbench`,
//! `shadelab-widgets`); this crate is their driver in the page: `fetch` (the bundle's
//! files) → [`WebWorkbench`] (the session's effects carried out in the event loop, the
//! editor, the pictures shown from the renderer's own targets with no readback).

mod app;
mod fetch;
mod page;
mod shown;
mod status;
mod still;
mod storage;
mod transfer;
mod url;

pub use app::WebWorkbench;
pub use shadelab_workbench::{REST, SETTLE};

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
        let mut options = eframe::WebOptions {
            // egui's dithering adds noise that follows a pixel's place on the canvas, so a panel
            // drawn once and copied (`still`) would differ by a level here and there from one
            // painted in place; and the window has no gradients for it to smooth.
            dithering: false,
            ..Default::default()
        };
        // WebGPU where the browser gives an adapter, else wgpu's GL backend on WebGL2, where
        // the original lab ran (docs/web.md says what differs there).
        if let eframe::egui_wgpu::WgpuSetup::CreateNew(setup) = &mut options.wgpu_options.wgpu_setup {
            setup.instance_descriptor.backends = eframe::wgpu::Backends::BROWSER_WEBGPU | eframe::wgpu::Backends::GL;
            // Timestamps where the browser has them: "How wrong" times each side's frame by
            // them (a browser's word that work is done comes too late to time a frame by).
            let device = std::sync::Arc::clone(&setup.device_descriptor);
            setup.device_descriptor = std::sync::Arc::new(move |adapter| {
                let mut descriptor = device(adapter);
                descriptor.required_features |= adapter.features() & eframe::wgpu::Features::TIMESTAMP_QUERY;
                descriptor
            });
        }
        let started = eframe::WebRunner::new()
            .start(canvas, options, Box::new(|cc| Ok(Box::new(WebWorkbench::fetching(cc, "bundle/")))))
            .await;
        if let Err(e) = started {
            let why = e.as_string().unwrap_or_else(|| format!("{e:?}"));
            log::error!("the workbench did not start: {why}");
            page::cannot_start(&format!("it gives the page neither WebGPU nor WebGL2 ({why})"));
        }
    });
}
