//! A static file server on 127.0.0.1 for the site: a browser gives WebGPU only to a secure
//! context, which a page from 127.0.0.1 is and a file:// page is not.

use std::io::{BufRead, BufReader, Write};
use std::net::TcpListener;
use std::path::{Component, Path, PathBuf};

/// Serves `root` on a free port until the process ends; the site's base URL.
pub fn serve(root: &Path) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").expect("a local port");
    let address = listener.local_addr().expect("an address");
    let root = root.to_owned();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let root = root.clone();
            std::thread::spawn(move || {
                let mut reader = BufReader::new(&stream);
                let mut request = String::new();
                if reader.read_line(&mut request).is_err() {
                    return;
                }
                // The headers, up to the empty line.
                let mut line = String::new();
                while reader.read_line(&mut line).is_ok_and(|n| n > 2) {
                    line.clear();
                }
                let path = request.split_whitespace().nth(1).unwrap_or("/");
                let response = match file(&root, path) {
                    Some((bytes, kind)) => {
                        let head = format!(
                            "HTTP/1.1 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
                            bytes.len()
                        );
                        [head.into_bytes(), bytes].concat()
                    }
                    None => b"HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n".to_vec(),
                };
                let _ = (&stream).write_all(&response);
            });
        }
    });
    format!("http://{address}/")
}

/// The file a URL path names under `root`, with its content type; none outside `root`.
fn file(root: &Path, url_path: &str) -> Option<(Vec<u8>, &'static str)> {
    let relative: PathBuf = url_path.split('?').next()?.trim_start_matches('/').into();
    if relative.components().any(|c| !matches!(c, Component::Normal(_))) {
        return None;
    }
    let path = if relative.as_os_str().is_empty() { root.join("index.html") } else { root.join(relative) };
    let kind = match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript",
        Some("wasm") => "application/wasm",
        Some("json") => "application/json",
        Some("png") => "image/png",
        Some("jpg" | "jpeg") => "image/jpeg",
        Some("css") => "text/css",
        _ => "application/octet-stream",
    };
    Some((std::fs::read(path).ok()?, kind))
}
