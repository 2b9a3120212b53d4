//! The student's files and saved views kept in the browser's storage, so a reload or a
//! closed tab loses nothing. Natively (tests, tools) nothing is kept.

/// The key a lab file is kept under.
pub fn key(lab: &str, file: &str) -> String {
    format!("shadelab/shaders/{lab}/{file}")
}

#[cfg(target_arch = "wasm32")]
fn local() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

/// The text kept under `key`, if any.
pub fn load(key: &str) -> Option<String> {
    #[cfg(target_arch = "wasm32")]
    return local()?.get_item(key).ok()?;
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = key;
        None
    }
}

/// Keeps `text` under `key`; false when the browser refused (storage full or disabled).
pub fn save(key: &str, text: &str) -> bool {
    #[cfg(target_arch = "wasm32")]
    return local().is_some_and(|s| s.set_item(key, text).is_ok());
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = (key, text);
        true
    }
}

/// Removes what is kept under `key`.
pub fn remove(key: &str) {
    #[cfg(target_arch = "wasm32")]
    if let Some(storage) = local() {
        let _ = storage.remove_item(key);
    }
    #[cfg(not(target_arch = "wasm32"))]
    let _ = key;
}

/// Where the page notes the student's code whose first frame is on the GPU, until the GPU
/// says it has finished: a note still there when the page starts again means that frame
/// never finished (a shader that does not end stalls the browser's GPU, which loses the device
/// or the tab), and the page then does not draw that code again by itself.
pub const DRAWING: &str = "shadelab/drawing";

/// Where the saved views are kept (`shadelab_workbench::views_to_json`).
pub const VIEWS: &str = "shadelab/views";
