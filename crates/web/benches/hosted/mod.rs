//! What the page's benches share: the site as a course hosts it (`./dev site`, the release
//! build, not the browser test's cheaper profile, since the benches time it), served from
//! 127.0.0.1, and headless Chromium on WebGPU opened beside it.
//!
//! With `SHADELAB_SITE` naming a site built before (`./dev site DIR`, of this checkout or of
//! another commit), a copy of that site is served instead of a new build: two builds timed in turn on
//! the same machine, as a change is measured against the code before it.

use crate::{cdp, serve};
use std::path::PathBuf;
use std::process::Command;

/// The served site and the browser.
pub struct Hosted {
    pub work: PathBuf,
    /// The page's address.
    pub base: String,
    pub browser: cdp::Browser,
}

impl Hosted {
    /// Builds the site into a fresh work folder named after `bench` (or copies the one
    /// `SHADELAB_SITE` names there), serves it and starts the browser; prints the browser the
    /// figures are of.
    pub fn open(bench: &str) -> Self {
        let root = shadelab_render::workspace_root();
        let work = std::env::temp_dir().join(format!("shadelab-{bench}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&work);
        std::fs::create_dir_all(&work).expect("the bench's work folder made");
        // The site served is the work folder's own, since a bench adds its pages to it.
        let site = work.join("site");
        let built = match std::env::var_os("SHADELAB_SITE") {
            Some(built) => {
                let built = PathBuf::from(built);
                assert!(built.join("index.html").is_file(), "SHADELAB_SITE: {} holds no site", built.display());
                println!("the site built in {}", built.display());
                Command::new("cp").arg("-r").arg(&built).arg(&site).status().expect("cp runs")
            }
            None => Command::new("bash").arg(root.join("dev")).arg("site").arg(&site).status().expect("bash runs"),
        };
        assert!(built.success(), "the site was not made");
        let base = serve::serve(&site);
        let mut browser = cdp::Browser::start(&work.join("profile"), cdp::Graphics::WebGpu);
        println!("{}\n", browser.evaluate("navigator.userAgent").as_str().unwrap_or("an unknown browser"));
        Self { work, base, browser }
    }
}

impl Hosted {
    /// Ends the browser, then removes the work folder (its profile with it).
    pub fn close(self) {
        let Self { work, browser, .. } = self;
        drop(browser);
        let _ = std::fs::remove_dir_all(work);
    }
}
