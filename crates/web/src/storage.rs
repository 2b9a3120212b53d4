//! The browser's storage, where the page keeps the student's files, their saved views and
//! its note of a first frame on the GPU ([`Store`]), so a reload or a closed tab loses
//! nothing. Natively (tests, tools) nothing is kept.

use shadelab_effects::polled::Store;

/// The browser's local storage.
#[derive(Clone, Copy, Debug, Default)]
pub struct Storage;

#[cfg(target_arch = "wasm32")]
fn local() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

impl Store for Storage {
    fn load(&self, key: &str) -> Option<String> {
        #[cfg(target_arch = "wasm32")]
        return local()?.get_item(key).ok()?;
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = key;
            None
        }
    }

    fn save(&self, key: &str, text: &str) -> bool {
        #[cfg(target_arch = "wasm32")]
        return local().is_some_and(|s| s.set_item(key, text).is_ok());
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = (key, text);
            true
        }
    }

    fn remove(&self, key: &str) {
        #[cfg(target_arch = "wasm32")]
        if let Some(storage) = local() {
            let _ = storage.remove_item(key);
        }
        #[cfg(not(target_arch = "wasm32"))]
        let _ = key;
    }
}
