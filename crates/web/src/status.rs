//! What the page shows, published as JSON in `window.shadelabStatus` after every frame: for
//! scripts that drive the page (the browser test), which cannot see inside the canvas. Its
//! state is the session's (`shadelab-workbench`) and the page driver's counters; it names
//! where each picture, control and the editor are, in CSS pixels, as the UI laid them out.

use serde::Serialize;
use shadelab_workbench::Summary;

#[derive(Clone, Debug, Default, Serialize)]
pub struct Status {
    /// "loading", "failed" or "ready".
    pub state: &'static str,
    pub failure: Option<String>,
    /// The session's state (the open lab and task, the diagnostics, the live verdicts, Check,
    /// the inspector), once the lab is ready.
    #[serde(flatten)]
    pub session: Summary,
    /// `[x, y, width, height]` of each lab's button, by the lab's name.
    pub labs: Vec<(String, [f32; 4])>,
    /// Compiles of the student's files so far (each settled edit is one).
    pub compiles: u64,
    /// Frames in which the pictures were drawn.
    pub draws: u64,
    /// The compile (see `compiles`) whose code the pictures last drawn show: the pictures are
    /// of the latest edit once this equals `compiles`.
    pub drawn_compile: u64,
    /// The last draw (see `draws`) whose frame the GPU has finished, the page's own painting
    /// of it included: from then on the canvas shows it.
    pub shown: u64,
    /// Frames the page has run, this one included.
    pub frames: u64,
    /// The window's panels this frame painted from copies, unchanged since the frame before.
    pub still: usize,
    pub frame_error: Option<String>,
    /// `[x, y, width, height]` of each picture shown, by "yours" and "reference".
    pub pictures: Vec<(String, [f32; 4])>,
    /// `[x, y, width, height]` of the part of the open file's text that shows.
    pub editor: Option<[f32; 4]>,
    /// The compare modes' buttons, by label.
    pub compare: Vec<(String, [f32; 4])>,
    /// The mean FLIP error of the difference picture last computed, and the draw (see
    /// `draws`) of the pictures it compares.
    pub difference: Option<(f32, u64)>,
    /// The view buttons, by label.
    pub views: Vec<(String, [f32; 4])>,
    /// The wipe's picture, `[x, y, width, height]`, and where its line is (0 to 1 of the
    /// width), while the wipe is shown.
    pub wipe: Option<([f32; 4], f32)>,
    /// The Download and Upload buttons.
    pub download_button: Option<[f32; 4]>,
    pub upload_button: Option<[f32; 4]>,
    /// What the last download or upload did.
    pub notice: Option<String>,
    /// The lab's files' tabs above the editor, by file name.
    pub tabs: Vec<(String, [f32; 4])>,
    /// The open file's name and its text's length in bytes.
    pub open_file: Option<(String, usize)>,
    /// The frame benchmark's timings so far, its failure, and whether it has finished.
    pub bench: Option<(Vec<shadelab_frame_bench::Timing>, Option<String>, bool)>,
    /// The kept code did not finish its first frame when the page last ran it, and is not
    /// drawn.
    pub abandoned: bool,
    /// What the page notes the open lab's code by while its first frame is on the GPU.
    pub files_key: Option<String>,
    /// Why the device was lost, once it is.
    pub device_lost: Option<String>,
    /// The inspector's close button.
    pub inspector_close: Option<[f32; 4]>,
    /// The task list's rows, by task id.
    pub tasks: Vec<(String, [f32; 4])>,
    /// The Check button.
    pub check_button: Option<[f32; 4]>,
    /// The parameters panel's controls by parameter name, its header under `panel` and its
    /// reset button under `reset`.
    pub parameter_controls: Vec<(String, [f32; 4])>,
    /// The views section's links by name, its save button under `save`, its header under
    /// `panel`, and the screenshot button under `screenshot`.
    pub view_links: Vec<(String, [f32; 4])>,
    /// Milliseconds the last draw of both pictures took on the CPU side (encoding and submit).
    pub draw_ms: f64,
    /// Milliseconds the last compile of the student's files took (into the scene shown).
    pub compile_ms: f64,
    /// The page's clock when this status was published: milliseconds since the page's
    /// navigation began (`performance.now()`), so that a script can time what it sees.
    pub now_ms: f64,
    /// The backend the page draws with: "webgpu" or "gl" (WebGL2).
    pub backend: Option<String>,
}

pub fn rect(r: egui::Rect) -> [f32; 4] {
    [r.min.x, r.min.y, r.width(), r.height()]
}

impl Status {
    /// Where the shared window laid out its controls.
    pub fn place(&mut self, layout: shadelab_widgets::Layout) {
        let rects = |places: Vec<(String, egui::Rect)>| places.into_iter().map(|(k, r)| (k, rect(r))).collect();
        self.labs = rects(layout.labs);
        self.tasks = rects(layout.tasks);
        self.check_button = layout.check.map(rect);
        self.parameter_controls = rects(layout.parameters);
        self.view_links = rects(layout.views);
        self.compare = rects(layout.toolbar.compare);
        self.views = rects(layout.toolbar.views);
        self.pictures = rects(layout.pictures.pictures.into_iter().map(|(c, r)| (c.to_owned(), r)).collect());
        self.wipe = layout.pictures.wipe.map(|(r, split)| (rect(r), split));
        self.inspector_close = layout.inspector_close.map(rect);
    }

    /// Publishes the status to the page (natively, nowhere), stamped with the page's clock,
    /// and tells a script waiting for the next one by the window's event `shadelabstatus`.
    pub fn publish(&mut self) {
        #[cfg(target_arch = "wasm32")]
        if let Some(performance) = web_sys::window().and_then(|w| w.performance()) {
            self.now_ms = performance.now();
        }
        #[cfg(target_arch = "wasm32")]
        if let (Some(window), Ok(json)) = (web_sys::window(), serde_json::to_string(self)) {
            let _ = js_sys::Reflect::set(&window, &"shadelabStatus".into(), &json.into());
            if let Ok(event) = web_sys::Event::new("shadelabstatus") {
                let _ = window.dispatch_event(&event);
            }
        }
    }
}
