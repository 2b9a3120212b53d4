//! The pixel inspector on the mutation suite: at pixels where a known mistake's picture
//! differs from the reference's, in each of the task's views, the first value that differs in
//! task order is one its own task computes; the reference against itself differs nowhere.

mod common;

use common::mutation_submission;
use shadelab_grade::manifest::{LoadedTask, load_tasks};
use shadelab_grade::mutation::{self, Expect};
use shadelab_render::inspect::Comparison;
use shadelab_render::scene::Camera;
use shadelab_render::{Gpu, Msaa, RenderRequest, Renderer, View, workspace_root};

const SIZE: [u32; 2] = [96, 72];

/// The requests of a task's views in its own scene (the final picture and each output's
/// view), one sample per pixel.
fn requests(task: &LoadedTask) -> Vec<RenderRequest> {
    let mut requests = Vec::new();
    for (view, _) in task.views(true).into_iter().filter(|(v, _)| v.scene.is_none()) {
        let outputs = view.outputs.as_deref().unwrap_or(&task.task.outputs);
        let mut shown: Vec<View> = outputs.iter().map(|o| o.view()).collect();
        shown.push(View::Final);
        shown.dedup();
        // The depth map is the light's picture, not the camera's: its pixels are no fragment of the scene.
        shown.retain(|v| *v != View::DepthMap);
        for shown in shown {
            let mut request = RenderRequest::new(&task.scene, SIZE[0], SIZE[1], view.time);
            request.view = shown;
            request.msaa = Msaa::Off;
            request.pcf = Some(task.task.pcf);
            request.sampling = view.sampling;
            request.camera = view.camera.as_ref().map(|p| Camera {
                position: p.position,
                target: p.target,
                ..task.scene.camera.clone()
            });
            requests.push(request);
        }
    }
    requests
}

/// Pixels inspected per view where the pictures differ, spread over them: where a student
/// would click.
const PIXELS_PER_VIEW: usize = 4;

/// Two channel values apart by more than a display step (or one of them not a number).
fn differ(a: f32, b: f32) -> bool {
    let d = (a - b).abs();
    d.is_nan() || d > 2.0 / 255.0
}

#[test]
fn the_inspector_names_the_value_each_mistake_changes_first() {
    let root = workspace_root();
    let gpu = Gpu::headless().unwrap();
    let scratch = std::env::temp_dir().join(format!("shadelab-inspector-{}", std::process::id()));
    let tasks = load_tasks(&root.join("tasks")).unwrap();
    let mut problems = Vec::new();
    let mut checked = 0;
    for task in tasks.iter().filter(|t| !t.lab().inspector_values().is_empty()) {
        let id = &task.task.id;
        assert!(
            task.lab().inspector_values().iter().any(|v| v.task == Some(id.as_str())),
            "{id}: the inspector shows no value of this task"
        );
        let mut reference = Renderer::new(&gpu, task.scene.clone(), &root.join("assets")).unwrap();
        reference.load_shaders(&root.join("solutions")).unwrap();
        let requests = requests(task);
        assert!(!requests.is_empty(), "{id}: a view in the task's own scene");

        for m in mutation::load(&root.join("tasks"), id).unwrap() {
            let Expect::Wrong { .. } = m.expect else { continue };
            let dir = mutation_submission(&scratch, task, &m);
            let mut student = Renderer::new(&gpu, task.scene.clone(), &root.join("assets")).unwrap();
            student.load_shaders(&dir).unwrap();
            let mut inspected = 0;
            for request in &requests {
                let (ours, theirs) = (student.render(request).unwrap().image, reference.render(request).unwrap().image);
                let differing: Vec<usize> = (0..ours.pixels.len())
                    .filter(|&i| (0..3).any(|c| differ(ours.pixels[i][c], theirs.pixels[i][c])))
                    .collect();
                // A few, spread over the differing pixels.
                for &i in differing.iter().step_by(differing.len().div_ceil(PIXELS_PER_VIEW).max(1)) {
                    let pixel = [i as u32 % SIZE[0], i as u32 / SIZE[0]];
                    let (s, r) = (student.inspect(request, pixel).unwrap(), reference.inspect(request, pixel).unwrap());
                    assert!(Comparison::new(&r, &r).first_difference().is_none(), "the reference is like itself");
                    let comparison = Comparison::new(&s, &r);
                    match comparison.first_difference() {
                        Some(row) if row.value.task == Some(id.as_str()) => {}
                        _ => problems.push(format!(
                            "{id}/{}: at {pixel:?} of {:?}: {}",
                            m.name,
                            request.view,
                            comparison.summary()
                        )),
                    }
                    inspected += 1;
                }
            }
            if inspected == 0 {
                problems.push(format!("{id}/{}: no view's picture differs", m.name));
            }
            checked += 1;
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    println!("{checked} wrong variants inspected");
    assert!(checked >= 13, "at least one wrong variant per task");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
