//! Files in and out of the page: downloads (the student's files as a submission zip, a
//! screenshot), and files or zips uploaded back through the browser's file picker (read as
//! `shadelab_grade::archive` reads them).

/// Offers `bytes` to the user as the download `name`.
#[cfg(target_arch = "wasm32")]
pub fn download(name: &str, bytes: &[u8], mime: &str) -> Result<(), String> {
    use wasm_bindgen::JsCast;
    let fail = |e: wasm_bindgen::JsValue| format!("the download failed: {e:?}");
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(fail)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(fail)?;
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let anchor: web_sys::HtmlAnchorElement = document.create_element("a").map_err(fail)?.unchecked_into();
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    web_sys::Url::revoke_object_url(&url).map_err(fail)
}

#[cfg(not(target_arch = "wasm32"))]
pub fn download(_name: &str, _bytes: &[u8], _mime: &str) -> Result<(), String> {
    Err("downloads are the browser's".into())
}

/// Files the user picked, by name, once they have been read.
pub type Picked = std::rc::Rc<std::cell::RefCell<Vec<(String, Vec<u8>)>>>;

/// Opens the browser's file picker for WGSL files and zips; what is picked arrives in `sink`.
#[cfg(target_arch = "wasm32")]
pub fn pick(sink: Picked, ctx: egui::Context) {
    use wasm_bindgen::JsCast;
    use wasm_bindgen::closure::Closure;
    let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
    let Ok(input) = document.create_element("input") else { return };
    let input: web_sys::HtmlInputElement = input.unchecked_into();
    input.set_type("file");
    input.set_accept(".wgsl,.zip");
    input.set_multiple(true);
    let picked = input.clone();
    let on_change = Closure::once_into_js(move || {
        let Some(files) = picked.files() else { return };
        for i in 0..files.length() {
            let Some(file) = files.get(i) else { continue };
            let (sink, ctx) = (sink.clone(), ctx.clone());
            wasm_bindgen_futures::spawn_local(async move {
                if let Ok(buffer) = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await {
                    sink.borrow_mut().push((file.name(), js_sys::Uint8Array::new(&buffer).to_vec()));
                    ctx.request_repaint();
                }
            });
        }
    });
    input.set_onchange(Some(on_change.unchecked_ref()));
    input.click();
}

#[cfg(not(target_arch = "wasm32"))]
pub fn pick(_sink: Picked, _ctx: egui::Context) {}
