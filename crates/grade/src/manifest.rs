//! Task manifests: `tasks/*.json`, one per task the grader judges.

use serde::{Deserialize, Serialize};
use shadelab_render::Scene;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// e.g. `shadow-2.3`.
    pub id: String,
    pub title: String,
    /// Markdown, relative to `tasks/`.
    pub instructions: String,
    /// Scene JSON, relative to `tasks/`.
    pub scene: String,
    /// The lab file holding the task's code, e.g. `shadow.wgsl`.
    pub file: String,
    /// The WGSL functions that are the task's code. Grading swaps exactly these into the
    /// reference, so that other tasks' mistakes cannot fail this one.
    pub functions: Vec<String>,
    /// What the task is judged on.
    pub outputs: Vec<Output>,
    #[serde(default = "default_size")]
    pub size: [u32; 2],
    /// Switches the extra task's PCF on in every view.
    #[serde(default)]
    pub pcf: bool,
    pub views: Views,
    /// Per output, replaces [`Output::default_threshold`].
    #[serde(default)]
    pub thresholds: std::collections::HashMap<Output, Threshold>,
}

impl Task {
    pub fn threshold(&self, output: Output) -> Threshold {
        self.thresholds.get(&output).copied().unwrap_or_else(|| output.default_threshold())
    }
}

/// The image a comparison looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Output {
    /// The lit (or environment-mapped) picture.
    Final,
    /// The shadow coefficient alone.
    ShadowTerm,
    /// The light's depth map.
    DepthMap,
}

impl Output {
    pub fn view(self) -> shadelab_render::View {
        match self {
            Output::Final => shadelab_render::View::Final,
            Output::ShadowTerm => shadelab_render::View::ShadowTerm,
            Output::DepthMap => shadelab_render::View::DepthMap,
        }
    }

    /// How close a student image must be to the reference's. The shadow term and the depth
    /// map are synthetic images in which every visible difference is a real one, so they
    /// count smaller per-pixel errors than the final picture. See the README for the figures
    /// these were chosen from.
    pub fn default_threshold(self) -> Threshold {
        match self {
            Output::Final => Threshold { flip_mean: 0.01, pixel_flip: 0.3, pixel_fraction: 0.002 },
            Output::ShadowTerm => Threshold { flip_mean: 0.01, pixel_flip: 0.1, pixel_fraction: 0.002 },
            Output::DepthMap => Threshold { flip_mean: 0.01, pixel_flip: 0.2, pixel_fraction: 0.002 },
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Output::Final => "final",
            Output::ShadowTerm => "shadow_term",
            Output::DepthMap => "depth_map",
        }
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Views {
    /// Students may run these (the workbench's check button).
    pub public: Vec<ViewSpec>,
    /// Instructor-only: other light angles and cameras, so a hard-coded picture fails.
    #[serde(default)]
    pub hidden: Vec<ViewSpec>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewSpec {
    pub name: String,
    /// Seconds into the animation: sets the light's angle (50°/s) and the figure's turn.
    #[serde(default)]
    pub time: f64,
    /// Another camera pose; the lens stays the scene's.
    #[serde(default)]
    pub camera: Option<Pose>,
    /// Another scene of the same lab for this view (relative to `tasks/`), such as an extreme
    /// case under `scenes/extreme/` as a hidden view.
    #[serde(default)]
    pub scene: Option<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    pub position: [f64; 3],
    pub target: [f64; 3],
}

/// When a student image counts as the reference's. See the README for how these were chosen.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threshold {
    /// Largest mean FLIP error.
    pub flip_mean: f32,
    /// A pixel "differs" when its FLIP error exceeds this...
    pub pixel_flip: f32,
    /// ...and at most this fraction of pixels may differ.
    pub pixel_fraction: f32,
}

fn default_size() -> [u32; 2] {
    [256, 192]
}

#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    #[error("cannot read {path}: {message}")]
    Read { path: String, message: String },
    #[error("{path}: {message}")]
    Invalid { path: String, message: String },
}

/// A task with its scene loaded.
#[derive(Clone, Debug)]
pub struct LoadedTask {
    pub task: Task,
    pub scene: Scene,
    /// The scenes views name instead of the task's, by their path in the manifest.
    pub view_scenes: std::collections::HashMap<String, Scene>,
    pub manifest_path: PathBuf,
}

impl LoadedTask {
    /// The views to grade: public, and hidden when asked for.
    pub fn views(&self, hidden: bool) -> Vec<(&ViewSpec, bool)> {
        let public = self.task.views.public.iter().map(|v| (v, false));
        let hidden_views = self.task.views.hidden.iter().filter(|_| hidden).map(|v| (v, true));
        public.chain(hidden_views).collect()
    }

    pub fn lab(&self) -> &str {
        &self.scene.lab
    }

    /// The scene `view` is rendered in, and its path relative to `tasks/`.
    pub fn scene_of<'a>(&'a self, view: &'a ViewSpec) -> (&'a str, &'a Scene) {
        match &view.scene {
            Some(path) => (path, &self.view_scenes[path]),
            None => (&self.task.scene, &self.scene),
        }
    }
}

/// Every `*.json` directly in `tasks_dir`, sorted by id.
pub fn load_tasks(tasks_dir: &Path) -> Result<Vec<LoadedTask>, ManifestError> {
    let read_err = |path: &Path, e: &dyn std::fmt::Display| ManifestError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let entries = std::fs::read_dir(tasks_dir).map_err(|e| read_err(tasks_dir, &e))?;
    let mut tasks = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| read_err(tasks_dir, &e))?.path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let text = std::fs::read_to_string(&path).map_err(|e| read_err(&path, &e))?;
        let invalid = |message: String| ManifestError::Invalid { path: path.display().to_string(), message };
        let task: Task = serde_json::from_str(&text).map_err(|e| invalid(e.to_string()))?;
        if task.functions.is_empty() || task.outputs.is_empty() || task.views.public.is_empty() {
            return Err(invalid("a task needs functions, outputs and at least one public view".into()));
        }
        let scene = Scene::load(&tasks_dir.join(&task.scene)).map_err(|e| invalid(e.to_string()))?;
        let mut view_scenes = std::collections::HashMap::new();
        for view in task.views.public.iter().chain(&task.views.hidden) {
            if let Some(other) = &view.scene {
                let s =
                    Scene::load(&tasks_dir.join(other)).map_err(|e| invalid(format!("view `{}`: {e}", view.name)))?;
                if s.lab != scene.lab {
                    return Err(invalid(format!(
                        "view `{}`: its scene is of the {} lab, not {}",
                        view.name, s.lab, scene.lab
                    )));
                }
                view_scenes.insert(other.clone(), s);
            }
        }
        tasks.push(LoadedTask { task, scene, view_scenes, manifest_path: path });
    }
    tasks.sort_by(|a, b| a.task.id.cmp(&b.task.id));
    Ok(tasks)
}
