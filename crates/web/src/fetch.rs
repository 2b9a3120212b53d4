//! The student bundle over HTTP: the page has no file system, so every file of
//! `shadelab-grade bundle`'s folder is fetched once at start, by the index the bundle holds
//! ([`shadelab_grade::bundle::INDEX`]).

#[cfg(target_arch = "wasm32")]
use shadelab_grade::bundle;
use shadelab_grade::bundle::Bundle;

/// The bundle served at `base` (a URL ending in `/`): its index, then every file it lists.
#[cfg(target_arch = "wasm32")]
pub async fn bundle(base: &str) -> Result<Bundle, String> {
    let fetched = async {
        let index = fetch_bytes(&format!("{base}{}", bundle::INDEX)).await?;
        let mut bundle = Bundle::default();
        for line in String::from_utf8_lossy(&index).lines().filter(|l| !l.is_empty()) {
            bundle.insert(line, fetch_bytes(&format!("{base}{line}")).await?);
        }
        Ok(bundle)
    };
    fetched.await.map_err(|e: String| format!("the lab's files could not be fetched from beside the page ({e})"))
}

/// Natively, where there is no page, the bundle folder at `base`.
#[cfg(not(target_arch = "wasm32"))]
pub async fn bundle(base: &str) -> Result<Bundle, String> {
    Bundle::read(std::path::Path::new(base)).map_err(|e| format!("the bundle at {base}: {e}"))
}

/// The body of `url`, or why there is none.
#[cfg(target_arch = "wasm32")]
async fn fetch_bytes(url: &str) -> Result<Vec<u8>, String> {
    use wasm_bindgen::JsCast;
    use wasm_bindgen_futures::JsFuture;
    let window = web_sys::window().ok_or("no window")?;
    let fail = |e: wasm_bindgen::JsValue| format!("{url}: {e:?}");
    let response: web_sys::Response = JsFuture::from(window.fetch_with_str(url)).await.map_err(fail)?.unchecked_into();
    if !response.ok() {
        return Err(format!("{url}: HTTP {}", response.status()));
    }
    let buffer = JsFuture::from(response.array_buffer().map_err(fail)?).await.map_err(fail)?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}
