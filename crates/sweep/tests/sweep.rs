//! The shadow sweep's ground truth against the renderer: a fine map with the lab's bias
//! agrees with exact ray-cast visibility almost everywhere, and no bias shows as acne.

use shadelab_render::{Gpu, workspace_root};
use shadelab_sweep::shadow::{self, Config, Filter};

#[test]
fn a_fine_shadow_map_agrees_with_ray_cast_visibility_and_no_bias_shows_as_acne() {
    let gpu = Gpu::headless().expect("a wgpu adapter (apt-get install mesa-vulkan-drivers)");
    let configs = [
        Config { map_size: 2048, filter: Filter::Hard, bias: 0.001 },
        Config { map_size: 1024, filter: Filter::Hard, bias: 0.0 },
    ];
    let rows = shadow::sweep(&gpu, &workspace_root(), &configs, &[2.0], |r| println!("{}", r.csv())).unwrap();
    let (fine, unbiased) = (&rows[0], &rows[1]);
    assert!(fine.pixels > 20_000, "{fine:?}");
    assert!(fine.misclassified() < 0.002, "{fine:?}");
    assert!(unbiased.false_shadow > 20 * fine.false_shadow.max(10), "{unbiased:?}");
    assert!(unbiased.visibility_rmse > 2.0 * fine.visibility_rmse, "{unbiased:?}");
}
