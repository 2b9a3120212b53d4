//! Helpers shared by the GPU tests: one device per test binary, scenes from tasks/, and the
//! camera/light projections that turn world points into pixels and texels.
#![allow(dead_code)]

use glam::{DMat4, DVec3, DVec4};
use shadelab_render::scene::FrameState;
use shadelab_render::{Gpu, RenderRequest, Renderer, Scene, workspace_root};
use std::path::PathBuf;
use std::sync::OnceLock;

pub const WIDTH: u32 = 400;
pub const HEIGHT: u32 = 300;

pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| Gpu::headless().expect("these tests need a wgpu adapter (apt-get install mesa-vulkan-drivers)"))
}

pub fn root() -> PathBuf {
    workspace_root()
}

pub fn shadow_scene() -> Scene {
    Scene::load(&root().join("tasks/scenes/shadow.json")).unwrap()
}

/// A renderer for `scene` with the lab's files from `shaders` (`"shaders"` or `"solutions"`).
pub fn renderer(scene: Scene, shaders: &str) -> Renderer {
    let mut renderer = Renderer::new(gpu(), scene, &root().join("assets")).unwrap();
    renderer.load_shaders(&root().join(shaders)).unwrap_or_else(|d| panic!("{shaders} must compile: {d:?}"));
    renderer
}

pub fn request(scene: &Scene, time: f64) -> RenderRequest {
    RenderRequest::new(scene, WIDTH, HEIGHT, time)
}

/// Pixel (x, y) where a world point lands on the camera's image, if on screen.
pub fn to_pixel(state: &FrameState, world: DVec3, width: u32, height: u32) -> Option<(u32, u32)> {
    let clip = state.projection * state.view * world.extend(1.0);
    project(clip, width, height)
}

/// Texel of a `size`² map where a world point lands in the light's view-projection `vp`.
pub fn to_texel(vp: DMat4, world: DVec3, size: u32) -> Option<(u32, u32)> {
    project(vp * world.extend(1.0), size, size)
}

fn project(clip: DVec4, width: u32, height: u32) -> Option<(u32, u32)> {
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.truncate() / clip.w;
    if ndc.x.abs() >= 1.0 || ndc.y.abs() >= 1.0 || !(0.0..=1.0).contains(&ndc.z) {
        return None;
    }
    let x = ((ndc.x * 0.5 + 0.5) * f64::from(width)) as u32;
    let y = ((0.5 - ndc.y * 0.5) * f64::from(height)) as u32;
    Some((x, y))
}

/// The light's view-projection at this instant, computed on the host.
pub fn light_view_projection(state: &FrameState) -> DMat4 {
    let light = state.light.as_ref().unwrap();
    light.projection * shadelab_render::math::look_at(light.position, light.target, light.up).unwrap()
}

/// Where the ray from the light through `through` meets the floor plane y = `floor_y`.
pub fn shadow_on_floor(state: &FrameState, through: DVec3, floor_y: f64) -> DVec3 {
    let light = state.light.as_ref().unwrap().position;
    let dir = through - light;
    light + dir * ((floor_y - light.y) / dir.y)
}

pub fn luminance(p: [f32; 4]) -> f32 {
    (p[0] + p[1] + p[2]) / 3.0
}
