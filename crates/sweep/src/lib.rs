//! Error against run time: the sweeps behind the `shadelab-sweep` command.
//!
//! [`shadow`] measures shadow maps (size × filter × bias) against exact ray-cast visibility,
//! [`filtering`] texture filtering and [`cubemap`] the cube map's face size against
//! supersampled references. Each writes a CSV and a PNG plot of error against render time
//! with its Pareto front.

pub mod cubemap;
pub mod filtering;
pub mod plot;
pub mod raycast;
pub mod shadow;
pub mod supersampled;

use plot::Point;
use shadelab_render::{FloatImage, Gpu, wgpu};
use std::fmt::Write;
use std::path::Path;

/// A linear colour's luminance as the sweeps measure it: the mean of its channels.
pub fn luminance(p: [f32; 4]) -> f64 {
    f64::from(p[0] + p[1] + p[2]) / 3.0
}

/// The luminance of `big` averaged over `factor` x `factor` blocks: a supersampled reference.
fn box_filtered_luminance(big: &FloatImage, factor: u32) -> Vec<f64> {
    let (width, height) = (big.width / factor, big.height / factor);
    (0..width * height)
        .map(|i| {
            let (x, y) = (i % width, i / width);
            let mut sum = 0.0;
            for dy in 0..factor {
                for dx in 0..factor {
                    sum += luminance(big.pixel(x * factor + dx, y * factor + dy));
                }
            }
            sum / f64::from(factor * factor)
        })
        .collect()
}

/// The rows of a sweep as CSV.
fn csv<R>(header: &str, rows: &[R], line: impl Fn(&R) -> String) -> String {
    let mut text = format!("{header}\n");
    for r in rows {
        writeln!(text, "{}", line(r)).expect("a String takes writes");
    }
    text
}

/// Runs the sweeps and writes `shadow`, `filtering` and `cubemap` `.csv` and `.png` files and
/// `summary.txt` to `out`; returns the summary (tables and Pareto fronts).
pub fn run(gpu: &Gpu, root: &Path, out: &Path, mut progress: impl FnMut(&str)) -> Result<String, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let write = |name: &str, text: &str| {
        std::fs::write(out.join(name), text).map_err(|e| format!("cannot write {}: {e}", out.join(name).display()))
    };
    let clock = match gpu.device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
        true => "the GPU's timestamps, from the first pass's start to the last one's end",
        false => "wall clock: encode, submit and wait (the adapter has no timestamp queries)",
    };
    let mut summary = format!("adapter: {}\nframe times: {clock}\n\n", gpu.summary());

    let rows = shadow::sweep(gpu, root, &shadow::all_configs(), &shadow::TIMES, |r| {
        progress(&format!("shadow {} {}² bias {}: {:.2} ms", r.filter.name(), r.map_size, r.bias, r.millis));
    })?;
    write("shadow.csv", &csv(shadow::Row::CSV_HEADER, &rows, shadow::Row::csv))?;
    let points: Vec<Point> = rows
        .iter()
        .map(|r| Point {
            series: r.filter.name().into(),
            label: format!("{} {} b={}", r.filter.name(), r.map_size, r.bias),
            millis: r.millis,
            error: r.visibility_rmse,
        })
        .collect();
    let title = format!("Shadow maps against exact visibility ({} configurations)", rows.len());
    plot::error_against_time(&title, "visibility RMSE", &points)
        .save(out.join("shadow.png"))
        .map_err(|e| e.to_string())?;
    writeln!(
        summary,
        "shadow maps: {:<17} {:>5} {:>7} {:>9} {:>9} {:>10} {:>8} {:>8} {:>8}",
        "filter", "size", "bias", "acne px", "missing", "misclass.", "RMSE", "FLIP", "ms"
    )
    .expect("a String takes writes");
    for r in &rows {
        writeln!(
            summary,
            "             {:<17} {:>5} {:>7} {:>9} {:>9} {:>9.2}% {:>8.4} {:>8.4} {:>8.2}",
            r.filter.name(),
            r.map_size,
            r.bias,
            r.false_shadow,
            r.missing_shadow,
            r.misclassified() * 100.0,
            r.visibility_rmse,
            r.flip_mean,
            r.millis
        )
        .expect("a String takes writes");
    }
    summary += "Pareto front (visibility RMSE against time):\n";
    for i in plot::pareto_front(&points) {
        writeln!(summary, "  {:<32} {:>8.2} ms  RMSE {:.4}", points[i].label, points[i].millis, points[i].error)
            .expect("a String takes writes");
    }

    progress("texture filtering");
    let rows = filtering::sweep(gpu, root)?;
    write("filtering.csv", &csv(filtering::Row::CSV_HEADER, &rows, filtering::Row::csv))?;
    let points: Vec<Point> = rows
        .iter()
        .map(|r| Point {
            series: if r.sampling.mipmaps { "mipmapped".into() } else { "level 0 only".into() },
            label: r.mode.into(),
            millis: r.millis,
            error: r.rmse,
        })
        .collect();
    plot::error_against_time("Texture filtering against a 256-sample reference", "luminance RMSE", &points)
        .save(out.join("filtering.png"))
        .map_err(|e| e.to_string())?;
    summary += "\ntexture filtering:\n";
    for r in &rows {
        writeln!(
            summary,
            "  {:<22} RMSE {:.4}  mean |err| {:.4}  {:>6.2} ms",
            r.mode, r.rmse, r.mean_abs_error, r.millis
        )
        .expect("a String takes writes");
    }

    progress("cube-map face sizes");
    let rows = cubemap::sweep(gpu, root, &cubemap::FACE_SIZES)?;
    write("cubemap.csv", &csv(cubemap::Row::CSV_HEADER, &rows, cubemap::Row::csv))?;
    let points: Vec<Point> = rows
        .iter()
        .map(|r| Point {
            series: "trilinear".into(),
            label: format!("{}² ({:.1} MB)", r.face_size, r.texture_bytes as f64 / 1e6),
            millis: r.millis,
            error: r.rmse,
        })
        .collect();
    plot::error_against_time("Cube-map face size against a 16-sample reference", "luminance RMSE", &points)
        .save(out.join("cubemap.png"))
        .map_err(|e| e.to_string())?;
    summary += "\ncube-map face size (trilinear):\n";
    for r in &rows {
        writeln!(
            summary,
            "  {:>5}²  {:>9} bytes  RMSE {:.4}  {:>6.2} ms",
            r.face_size, r.texture_bytes, r.rmse, r.millis
        )
        .expect("a String takes writes");
    }
    write("summary.txt", &summary)?;
    Ok(summary)
}
