//! The site as `./dev site` lays it out (the page, its wasm and JavaScript, the bundle and the
//! list of its files), built for the test with a cheaper profile than the release build a
//! course hosts: the test drives the page rather than timing it, and a cold optimised wasm
//! build took most of the test's time. The profile (`browser-test` in the workspace's
//! `Cargo.toml`) is the dev profile without debug info, so it neither waits for nor replaces
//! a release build.
//!
//! The build is also the wasm32 lint gate: the workspace's crates are compiled through
//! clippy's driver with warnings denied, as `cargo clippy -- -D warnings` would check them. A
//! separate `cargo clippy --target wasm32-unknown-unknown` checked every dependency once more
//! without code generation, two minutes of CI for nothing this build does not see.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The cargo profile the test's wasm is built with.
const PROFILE: &str = "browser-test";
/// Its target folder, under the workspace's: a folder of its own, so that the build never
/// waits for cargo's lock on the native one (`./dev test` starts this same build early, while
/// the native tests run, and the test then finds it done).
const TARGET: &str = "target/web-test";

/// The arguments `cargo clippy -- -D warnings` hands its driver, in the form the driver reads
/// them (`CLIPPY_ARGS`, separated as cargo-clippy separates them). The driver tells cargo it
/// read the variable, so a change of it rebuilds rather than serving an unlinted artifact.
const CLIPPY_ARGS: &str = "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__";

#[derive(Debug, thiserror::Error)]
pub enum SiteError {
    #[error("{0} could not run: {1}")]
    Spawn(&'static str, std::io::Error),
    #[error("{0} failed ({1})")]
    Failed(String, std::process::ExitStatus),
    #[error("the build named no shadelab_web.wasm")]
    NoWasm,
    #[error("clippy's driver was not found beside {0}: install the clippy component (rust-toolchain.toml lists it)")]
    NoClippy(String),
    #[error("the bundle: {0}")]
    Bundle(#[from] shadelab_grade::bundle::BundleError),
    #[error("{}: {source}", path.display())]
    File { path: PathBuf, source: std::io::Error },
}

fn run(what: &'static str, command: &mut Command) -> Result<std::process::Output, SiteError> {
    let output = command.stderr(Stdio::inherit()).output().map_err(|e| SiteError::Spawn(what, e))?;
    if !output.status.success() {
        return Err(SiteError::Failed(what.to_owned(), output.status));
    }
    Ok(output)
}

/// The version of the wasm-bindgen crate the build links (Cargo.lock's), which the CLI must be.
fn bindgen_version(root: &Path) -> Result<String, SiteError> {
    let lock = root.join("Cargo.lock");
    let text = std::fs::read_to_string(&lock).map_err(|e| SiteError::File { path: lock.clone(), source: e })?;
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line == "name = \"wasm-bindgen\""
            && let Some(version) = lines.next().and_then(|l| l.strip_prefix("version = \""))
        {
            return Ok(version.trim_end_matches('"').to_owned());
        }
    }
    Err(SiteError::File { path: lock, source: std::io::Error::other("no wasm-bindgen in it") })
}

/// The cargo that runs the tests, so the site is built by the same toolchain.
fn cargo() -> PathBuf {
    PathBuf::from(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

/// Clippy's driver of that toolchain: beside its cargo, where rustup and the distributions'
/// packages put it.
fn clippy_driver() -> Result<PathBuf, SiteError> {
    let cargo = cargo();
    let driver = cargo.with_file_name(format!("clippy-driver{}", std::env::consts::EXE_SUFFIX));
    if driver.is_file() { Ok(driver) } else { Err(SiteError::NoClippy(cargo.display().to_string())) }
}

/// Builds the site of the checkout at `root` into `out`: installs the wasm target and the
/// matching wasm-bindgen CLI when missing, as `./dev site` does. One build at a time: the
/// tests that each build a site would otherwise install the CLI twice at once.
pub fn build(root: &Path, out: &Path) -> Result<(), SiteError> {
    static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _building = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    // Already there on most machines; an offline one with the target installed goes on.
    let _ = Command::new("rustup").args(["target", "add", "wasm32-unknown-unknown"]).output();
    let version = bindgen_version(root)?;
    let installed = Command::new("wasm-bindgen").arg("--version").output().ok();
    if installed.is_none_or(|o| String::from_utf8_lossy(&o.stdout).trim() != format!("wasm-bindgen {version}")) {
        run(
            "cargo install wasm-bindgen-cli",
            Command::new("cargo").args(["install", "-q", "--force", "wasm-bindgen-cli", "--version", &version]),
        )?;
    }
    let built = run(
        "the wasm build with clippy's lints",
        Command::new(cargo())
            .current_dir(root)
            .args(["build", "--target", "wasm32-unknown-unknown", "-p", "shadelab-web", "--message-format=json"])
            .args(["--profile", PROFILE, "--target-dir", TARGET])
            .env("RUSTC_WORKSPACE_WRAPPER", clippy_driver()?)
            .env("CLIPPY_ARGS", CLIPPY_ARGS),
    )?;
    let wasm = String::from_utf8_lossy(&built.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == "shadelab_web")
        .flat_map(|m| m["filenames"].as_array().cloned().unwrap_or_default())
        .filter_map(|f| f.as_str().map(PathBuf::from))
        .find(|f| f.extension().is_some_and(|e| e == "wasm"))
        .ok_or(SiteError::NoWasm)?;
    let _ = std::fs::remove_dir_all(out);
    std::fs::create_dir_all(out).map_err(|e| SiteError::File { path: out.to_owned(), source: e })?;
    run(
        "wasm-bindgen",
        Command::new("wasm-bindgen").args(["--target", "web", "--no-typescript", "--out-dir"]).arg(out).arg(&wasm),
    )?;
    let page = root.join("crates/web/index.html");
    std::fs::copy(&page, out.join("index.html")).map_err(|e| SiteError::File { path: page, source: e })?;
    shadelab_grade::bundle::write(root, &out.join("bundle"))?;
    Ok(())
}
