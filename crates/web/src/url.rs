//! The page's address: what its query string asks for (`?lab=envmap`, `?bench`).

/// The page's query string, `?bench&lab=envmap` say (natively, none).
pub fn query() -> String {
    #[cfg(target_arch = "wasm32")]
    return web_sys::window().and_then(|w| w.location().search().ok()).unwrap_or_default();
    #[cfg(not(target_arch = "wasm32"))]
    String::new()
}

/// The value of `key` in the query (`lab=envmap`), or "" for a bare `key`.
pub fn param(query: &str, key: &str) -> Option<String> {
    query.trim_start_matches('?').split('&').find_map(|pair| {
        let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
        (k == key).then(|| v.to_owned())
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn query_parameters() {
        assert_eq!(super::param("?bench&lab=envmap", "lab").as_deref(), Some("envmap"));
        assert_eq!(super::param("?bench&lab=envmap", "bench").as_deref(), Some(""));
        assert_eq!(super::param("", "bench"), None);
    }
}
