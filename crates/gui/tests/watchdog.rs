//! The watchdog, in a test binary of its own: the shader it gives up on keeps a CPU busy until
//! the process ends, which must not slow other tests down.
//!
//! The binary has its own `main` (libtest-mimic's harness, which reads libtest's arguments)
//! rather than the test harness's: the frame the watchdog gave up on is still running in the
//! driver when the test ends, and the C library's exit handlers (Mesa's and LLVM's) tear the
//! driver down under it, which now and then crashed the process after the test had passed. So
//! it ends without them.
//!
//! How long the slow shader below stalls a frame, and so every bound here, was measured on
//! lavapipe; a GPU runs it in milliseconds and the watchdog never fires. On llvmpipe's GL the
//! abandoned frame keeps the driver's rasterizer threads, so a new worker's first frame waits
//! for it: the recovery bound only holds on Vulkan, where each device has its own. On another
//! adapter the harness reports the test as ignored, with the reason.

mod common;

use common::{copy_dir, step_until, workbench};
use egui_kittest::kittest::Queryable;
use libtest_mimic::{Arguments, Trial};
use shadelab::ShaderStatus;
use shadelab_render::workspace_root;
use std::time::{Duration, Instant};

const NAME: &str = "a_shader_that_runs_too_long_is_given_up_on_and_the_next_save_resumes";

/// Runs the test as libtest would (filters, `--skip`, `--exact`, `--list`, `--ignored`, ...),
/// then ends the process at once with its verdict.
fn main() {
    use std::io::Write as _;
    let args = Arguments::from_args();
    // The worker's warnings (a picture that did not render) go to the test's output.
    let _ =
        env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).is_test(true).try_init();
    let adapter =
        shadelab_render::Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)").summary();
    let lavapipe = adapter.is_llvmpipe() && adapter.backend == shadelab_render::wgpu::Backend::Vulkan;
    if !args.list {
        println!("adapter: {adapter}");
    }
    if !lavapipe && !args.list {
        eprintln!("{NAME}: ignored: the stalling shader's timings hold on lavapipe (Vulkan), not on {adapter}");
    }
    let trial = Trial::test(NAME, || {
        a_shader_that_runs_too_long_is_given_up_on_and_the_next_save_resumes();
        Ok(())
    })
    .with_ignored_flag(!lavapipe);
    let conclusion = libtest_mimic::run(&args, vec![trial]);
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    let code = if conclusion.has_failed() { 101 } else { 0 };
    #[cfg(unix)]
    // SAFETY: `_exit` ends the process; nothing after it runs.
    unsafe {
        libc::_exit(code)
    }
    #[cfg(not(unix))]
    std::process::exit(code)
}

fn a_shader_that_runs_too_long_is_given_up_on_and_the_next_save_resumes() {
    let scratch = tempfile::tempdir().unwrap();
    let shaders = scratch.path().join("shaders");
    copy_dir(&workspace_root().join("solutions"), &shaders);
    // Shorter than the workbench's 5 s, still far above a normal frame with a cold shader cache.
    let watchdog = Duration::from_secs(3);
    let mut harness = workbench(shaders.clone(), "envmap-3.3", watchdog);
    step_until(&mut harness, "the first frame", |a| {
        a.frame_id().is_some() && matches!(a.session().shaders(), ShaderStatus::Good { .. })
    });
    let first = harness.state().worker_generation();
    assert_eq!(harness.state().frame_worker(), Some(first), "the first worker drew the first frame");

    // llvmpipe ends every invocation's loops after 65 535 iterations in all, so no loop is
    // endless there; this one stays just under that with a heavy body and keeps one frame
    // busy for about 50 s (48.7 s measured at 420 x 310 with 4x MSAA on two cores), far past
    // the watchdog and past the bound below. On a machine with more cores it may end sooner,
    // within the bound: the worker's generation says whether a new worker drew the fix.
    let file = shaders.join("envmap/envmap.wgsl");
    let good = std::fs::read_to_string(&file).unwrap();
    let slow = good.replacen(
        "fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {",
        &format!(
            "fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {{\n    var n = 1u;\n    for (var i = 0u; i < 60000u; i++) {{\n{}    }}\n    if n == 7u {{ discard; }}",
            "        n = n * 1664525u + 1013904223u;\n        n = (n ^ (n >> 13u)) * 747796405u;\n        n = (n ^ (n >> 7u)) * 2891336453u;\n        n = (n ^ (n >> 17u)) * 1664525u + i;\n".repeat(3)
        ),
        1,
    );
    assert_ne!(slow, good);
    let saved = Instant::now();
    std::fs::write(&file, &slow).unwrap();
    step_until(&mut harness, "the watchdog", |a| a.session().stalled().is_some());
    let noticed = saved.elapsed();
    println!(
        "noticed a frame that runs too long {:.1} s after the save (watchdog {watchdog:?})",
        noticed.as_secs_f64()
    );
    assert!(noticed >= watchdog && noticed < watchdog + Duration::from_secs(10), "{noticed:?}");
    assert!(harness.query_by_label_contains("Stopped waiting").is_some());
    assert_eq!(harness.state().worker_generation(), first + 1, "the watchdog replaced the render worker");

    // The fix: the next save brings the student's picture back, on a new worker, long before
    // the abandoned one could have finished its frame.
    let fixed = Instant::now();
    std::fs::write(&file, &good).unwrap();
    step_until(&mut harness, "the fix", |a| {
        a.session().stalled().is_none() && matches!(a.session().shaders(), ShaderStatus::Good { .. })
    });
    let id = harness.state().frame_id();
    harness.state_mut().set_time(1.0);
    // The new worker draws the placeholder grey until it has the student's shaders, and a frame
    // of it asked for before the reload may still arrive after it: wait for the student's own.
    let drawn = |a: &shadelab::Workbench| {
        a.student_image().is_some_and(|student| student.pixels().any(|p| p.0 != [60, 60, 60, 255]))
    };
    step_until(&mut harness, "the student's picture after the fix", |a| {
        a.frame_id() != id && a.session().settled() && drawn(a)
    });
    let recovered = fixed.elapsed();
    println!("the fixed shader rendered {:.1} s after its save", recovered.as_secs_f64());
    assert_eq!(
        harness.state().frame_worker(),
        Some(first + 1),
        "the new worker drew the fix, not the abandoned one finishing its frame"
    );
    assert!(recovered < Duration::from_secs(20), "{recovered:?}");
}
