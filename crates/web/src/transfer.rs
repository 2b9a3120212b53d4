//! Files in and out of the page: the student's files downloaded as a submission (a zip laid
//! out like `shaders/`), and files or zips uploaded back through the browser's file picker.

use shadelab_grade::zip::{self, Zip};
use shadelab_render::Lab;
use shadelab_render::shader::SourceFile;
use std::path::Path;

/// The submission zip of `files`: `(lab, file name, text)`, each as `<lab>/<file>`.
pub fn submission(files: &[(Lab, String, String)]) -> Vec<u8> {
    let mut zip = Zip::default();
    for (lab, name, text) in files {
        zip.add(&format!("{}/{name}", lab.name()), text.as_bytes(), false);
    }
    zip.finish()
}

/// An uploaded file's lab files: a zip's entries, or the file itself, each placed by its name
/// (`shadow/light.wgsl`, `shaders/shadow/light.wgsl` or just `light.wgsl`) and decoded as the
/// native workbench decodes a saved file. Names no lab has are listed as skipped.
pub fn unpack(name: &str, bytes: &[u8]) -> Result<Unpacked, String> {
    let entries = if name.to_ascii_lowercase().ends_with(".zip") {
        zip::read(bytes).map_err(|e| format!("{name}: {e}"))?
    } else {
        vec![(name.to_owned(), bytes.to_vec())]
    };
    let mut unpacked = Unpacked::default();
    for (path, bytes) in entries {
        let path = path.replace('\\', "/");
        let mut parts = path.rsplit('/');
        let file = parts.next().unwrap_or_default().to_owned();
        let folder = parts.next();
        let lab = Lab::ALL
            .iter()
            .copied()
            .filter(|lab| lab.files().contains(&file.as_str()))
            .find(|lab| folder.is_none_or(|f| f == lab.name() || Lab::ALL.iter().all(|l| l.name() != f)));
        let Some(lab) = lab else {
            unpacked.skipped.push(path);
            continue;
        };
        let shown = Path::new("shaders").join(lab.name()).join(&file);
        match SourceFile::from_bytes(&shown, bytes) {
            Ok(source) => unpacked.files.push((lab, file, source.text.clone())),
            Err(d) => return Err(d.to_string()),
        }
    }
    Ok(unpacked)
}

#[derive(Debug, Default)]
pub struct Unpacked {
    pub files: Vec<(Lab, String, String)>,
    pub skipped: Vec<String>,
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_downloaded_submission_uploads_back_and_strays_are_named() {
        let [shadow, envmap] = ["shadow", "envmap"].map(|name| Lab::from_name(name).unwrap());
        let files = vec![
            (shadow, "light.wgsl".to_owned(), "fn a() {}\n".to_owned()),
            (envmap, "envmap.wgsl".to_owned(), "fn b() {}\n".to_owned()),
        ];
        let zip = submission(&files);
        assert_eq!(unpack("submission.zip", &zip).unwrap().files, files);
        // A file on its own, saved by Notepad as UTF-16, is placed by its name.
        let utf16: Vec<u8> =
            [0xff, 0xfe].into_iter().chain("fn c() {}".encode_utf16().flat_map(u16::to_le_bytes)).collect();
        let one = unpack("shadow.wgsl", &utf16).unwrap();
        assert_eq!(one.files, vec![(shadow, "shadow.wgsl".to_owned(), "fn c() {}".to_owned())]);
        let stray = unpack("notes.txt", b"hello").unwrap();
        assert!(stray.files.is_empty() && stray.skipped == ["notes.txt"]);
        assert!(unpack("broken.zip", b"PK no").is_err());
    }
}
