//! The pixel inspector on the mutation suite: at pixels where a known mistake's picture
//! differs from the reference's, in each of the task's views in its own scene (in the views of
//! other scenes when none there differs), the first value that differs in task order is one
//! its own task computes; the reference read by two renderers of its own differs nowhere.
//! Every wrong variant of the catalogue on disk is inspected, lab by lab.

mod common;

use common::mutation_submission;
use shadelab_grade::manifest::{LoadedTask, load_tasks};
use shadelab_grade::mutation::{self, Expect};
use shadelab_render::inspect::Comparison;
use shadelab_render::scene::{Camera, Scene};
use shadelab_render::{Gpu, Msaa, RenderRequest, Renderer, View, workspace_root};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

const SIZE: [u32; 2] = [96, 72];

/// The requests of a task's views (the final picture and each output's view), one sample
/// per pixel, each with its scene and the scene's path: those in the task's own scene when
/// `own_scene`, the others' otherwise.
fn requests(task: &LoadedTask, own_scene: bool) -> Vec<(&str, &Scene, RenderRequest)> {
    let mut requests = Vec::new();
    for (view, _) in task.views(true).into_iter().filter(|(v, _)| v.scene.is_none() == own_scene) {
        let (path, scene) = task.scene_of(view);
        let outputs = view.outputs.as_deref().unwrap_or(&task.task.outputs);
        let mut shown: Vec<View> = outputs.iter().map(|o| o.view()).collect();
        shown.push(View::Final);
        shown.dedup();
        // The depth map is the light's picture, not the camera's: its pixels are no fragment of the scene.
        shown.retain(|v| *v != View::DepthMap);
        for shown in shown {
            let mut request = RenderRequest::new(scene, SIZE[0], SIZE[1], view.time);
            request.view = shown;
            request.msaa = Msaa::Off;
            request.pcf = Some(view.pcf.unwrap_or(task.task.pcf));
            request.sampling = view.sampling;
            request.camera =
                view.camera.as_ref().map(|p| Camera { position: p.position, target: p.target, ..scene.camera.clone() });
            requests.push((path, scene, request));
        }
    }
    requests
}

/// The renderer of `scene` (at `path`) with `shaders`: made when first asked for, kept in
/// `renderers` by the scene's path.
fn renderer<'a>(
    renderers: &'a mut HashMap<String, Renderer>,
    gpu: &Gpu,
    (path, scene): (&str, &Scene),
    shaders: &Path,
) -> &'a mut Renderer {
    renderers.entry(path.to_owned()).or_insert_with(|| {
        let mut r = Renderer::new(gpu, scene.clone(), &workspace_root().join("assets")).unwrap();
        r.load_shaders(shaders).unwrap();
        r
    })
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
    let scratch = common::scratch("inspector");
    let tasks = load_tasks(&root.join("tasks")).unwrap();
    let mut problems = Vec::new();
    // The wrong variants inspected, by lab: (task, variant).
    let mut inspected_by_lab: BTreeMap<String, BTreeSet<(String, String)>> = BTreeMap::new();
    // A second renderer of the reference per scene, kept across tasks: its readings are
    // compared with those of the task's own reference renderers.
    let mut twins = HashMap::new();
    for task in tasks.iter().filter(|t| !t.lab().inspector_values().is_empty()) {
        let id = &task.task.id;
        assert!(
            task.lab().inspector_values().iter().any(|v| v.task == Some(id.as_str())),
            "{id}: the inspector shows no value of this task"
        );
        let own = requests(task, true);
        assert!(!own.is_empty(), "{id}: a view in the task's own scene");
        let others = requests(task, false);
        // A renderer per scene and side, made when a view first needs it; the reference's are
        // kept across the task's mistakes.
        let (mut references, mut students) = (HashMap::new(), HashMap::new());
        let solutions = root.join("solutions");

        for m in mutation::load(&root.join("tasks"), id).unwrap() {
            let Expect::Wrong { .. } = m.expect else { continue };
            let dir = mutation_submission(scratch.path(), task, &m);
            students.clear();
            let mut inspected = 0;
            // The views of other scenes (extreme cases, a glowing floor) only for a mistake
            // that the task's own scene does not show.
            for requests in [&own, &others] {
                if inspected > 0 {
                    break;
                }
                for &(path, scene, ref request) in requests {
                    let reference = renderer(&mut references, &gpu, (path, scene), &solutions);
                    let student = renderer(&mut students, &gpu, (path, scene), &dir);
                    let theirs = reference.render(request).unwrap().image;
                    let ours = student.render(request).unwrap().image;
                    let differing: Vec<usize> = (0..ours.pixels.len())
                        .filter(|&i| (0..3).any(|c| differ(ours.pixels[i][c], theirs.pixels[i][c])))
                        .collect();
                    // A few, spread over the differing pixels.
                    for &i in differing.iter().step_by(differing.len().div_ceil(PIXELS_PER_VIEW).max(1)) {
                        let pixel = [i as u32 % SIZE[0], i as u32 / SIZE[0]];
                        let (r, s) =
                            (reference.inspect(request, pixel).unwrap(), student.inspect(request, pixel).unwrap());
                        let twin = renderer(&mut twins, &gpu, (path, scene), &solutions);
                        let twin = twin.inspect(request, pixel).unwrap();
                        if let Some(row) = Comparison::new(&twin, &r).first_difference() {
                            problems.push(format!(
                                "the reference read by two renderers differs at {pixel:?} of {:?} in {path}: {}: {}",
                                request.view,
                                row.value.name,
                                Comparison::new(&twin, &r).summary()
                            ));
                        }
                        let comparison = Comparison::new(&s, &r);
                        match comparison.first_difference() {
                            Some(row) if row.value.task == Some(id.as_str()) => {}
                            _ => problems.push(format!(
                                "{id}/{}: at {pixel:?} of {:?} in {path}: {}",
                                m.name,
                                request.view,
                                comparison.summary()
                            )),
                        }
                        inspected += 1;
                    }
                }
            }
            if inspected == 0 {
                problems.push(format!("{id}/{}: no view's picture differs", m.name));
            }
            inspected_by_lab.entry(task.lab().name().to_owned()).or_default().insert((id.clone(), m.name.clone()));
        }
    }
    let counts: Vec<String> = inspected_by_lab.iter().map(|(lab, v)| format!("{lab} {}", v.len())).collect();
    println!("wrong variants inspected: {}", counts.join(", "));
    assert_eq!(inspected_by_lab, catalogue_wrong_variants(&tasks), "every wrong variant on disk, lab by lab");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The wrong variants of the catalogue on disk, by lab: each `tasks/mutations/<task>/wrong-*.wgsl`
/// of a task whose lab's inspector shows a value of its own.
fn catalogue_wrong_variants(tasks: &[LoadedTask]) -> BTreeMap<String, BTreeSet<(String, String)>> {
    let mut wrong: BTreeMap<String, BTreeSet<(String, String)>> = BTreeMap::new();
    for task in tasks.iter().filter(|t| !t.lab().inspector_values().is_empty()) {
        let folder = workspace_root().join("tasks/mutations").join(&task.task.id);
        let entries = std::fs::read_dir(&folder).unwrap_or_else(|e| panic!("{}: {e}", folder.display()));
        for entry in entries {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            if let Some(stem) = name.strip_suffix(".wgsl").filter(|s| s.starts_with("wrong-")) {
                let lab = wrong.entry(task.lab().name().to_owned()).or_default();
                lab.insert((task.task.id.clone(), stem.to_owned()));
            }
        }
    }
    assert!(wrong.values().all(|v| !v.is_empty()), "a wrong variant in every lab: {wrong:?}");
    wrong
}
