//! Task manifests: `tasks/*.json`, one per task the grader judges.

use serde::{Deserialize, Serialize};
use shadelab_render::assets::Assets;
use shadelab_render::scene::SceneError;
use shadelab_render::{Lab, Scene};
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
    /// Parameters a solution may set to another value than the scene's, within a range; the
    /// reference is rendered at the ends of each range and a student's render passes where it
    /// lies between them (see [`crate::metric`]).
    #[serde(default)]
    pub accepts: Vec<Accepted>,
    pub views: Views,
    /// Per output, replaces [`Output::default_tolerance`].
    #[serde(default)]
    pub tolerances: std::collections::HashMap<Output, Tolerance>,
    /// What the task is worth.
    #[serde(default = "one_point")]
    pub points: f64,
    /// Counted beyond the assignment's maximum (the lab's extra task).
    #[serde(default)]
    pub extra_credit: bool,
    /// Whether some views passing earn a share of the points (each view an equal share); off,
    /// the task earns its points only when every view passes.
    #[serde(default = "yes")]
    pub partial_credit: bool,
}

impl Task {
    pub fn tolerance(&self, output: Output) -> Tolerance {
        self.tolerances.get(&output).copied().unwrap_or_else(|| output.default_tolerance())
    }
}

/// A scene parameter a solution may choose within a range.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Accepted {
    pub parameter: Parameter,
    pub from: f64,
    pub to: f64,
}

/// A scene's number a task accepts a range of: the same ones the workbench's panel turns.
pub use shadelab_render::Parameter;

/// What a comparison looks at: an image a view renders, and how its pixels are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Output {
    /// The lit (or environment-mapped) picture, judged as a person sees it (FLIP).
    Final,
    /// The same picture's colour values, per channel: for a task whose result is the colour
    /// itself (Task 2.5's shading formula), where a change FLIP barely sees is still wrong.
    Colour,
    /// The shadow coefficient alone, in coefficient units.
    ShadowTerm,
    /// The light's depth map, in distance from the light.
    DepthMap,
    /// The direction the environment is looked up in, in degrees.
    Direction,
    /// The final picture of a scene whose environment's colour encodes its direction
    /// (`assets/textures/directions`), decoded back into a direction: what the cube lookup
    /// returned, in degrees.
    SampledDirection,
    /// Which mip level the lookup read: the picture with every level of the texture one
    /// colour (the lab's mip-level view), decoded back into a level, in levels.
    MipLevel,
}

impl Output {
    pub fn view(self) -> shadelab_render::View {
        match self {
            Output::Final | Output::Colour | Output::SampledDirection | Output::MipLevel => {
                shadelab_render::View::Final
            }
            Output::ShadowTerm => shadelab_render::View::ShadowTerm,
            Output::DepthMap => shadelab_render::View::DepthMap,
            Output::Direction => shadelab_render::View::Direction,
        }
    }

    pub fn unit(self) -> Unit {
        match self {
            Output::Final => Unit::Flip,
            Output::Colour => Unit::Display,
            Output::MipLevel => Unit::Levels,
            Output::ShadowTerm => Unit::Coefficient,
            Output::DepthMap => Unit::DepthRange,
            Output::Direction | Output::SampledDirection => Unit::Degrees,
        }
    }

    /// Whether the output is a quantity rather than a picture. Quantities are rendered with
    /// one sample per pixel: multisampling would average two surfaces' values at every edge.
    pub fn is_quantity(self) -> bool {
        self != Output::Final
    }

    /// How close a student's render must be to the reference's, in the output's unit.
    /// - The picture: FLIP; a pixel differs visibly above 0.3.
    /// - The shadow coefficient: half of one 3x3 PCF tap (1/9), so one tap more or less in
    ///   shadow counts and float rounding does not.
    /// - The depth map: 0.2% of the light's depth range (3.6 cm of the lab's 18 units), four
    ///   times the half-float resolution of the view near the far plane.
    /// - Directions: half a degree per pixel (the lab camera's pixels are 0.16° apart), and a
    ///   degree for a sampled direction, which also carries the texture's 8-bit rounding.
    /// - Colour values: 0.006, one and a half 8-bit steps of the displayed value.
    /// - Mip levels: a quarter of a level.
    ///
    /// At most 0.2% of the judged pixels may exceed that (silhouette pixels whose coverage
    /// flips with rounding), and the mean error is bounded too.
    pub fn default_tolerance(self) -> Tolerance {
        match self {
            Output::Final => Tolerance { pixel: 0.3, fraction: 0.002, mean: 0.01 },
            Output::Colour => Tolerance { pixel: 0.006, fraction: 0.002, mean: 0.001 },
            Output::MipLevel => Tolerance { pixel: 0.25, fraction: 0.002, mean: 0.05 },
            Output::ShadowTerm => Tolerance { pixel: 0.05, fraction: 0.002, mean: 0.01 },
            Output::DepthMap => Tolerance { pixel: 0.002, fraction: 0.002, mean: 0.001 },
            Output::Direction => Tolerance { pixel: 0.5, fraction: 0.002, mean: 0.1 },
            Output::SampledDirection => Tolerance { pixel: 1.0, fraction: 0.002, mean: 0.2 },
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Output::Final => "final",
            Output::Colour => "colour",
            Output::MipLevel => "mip_level",
            Output::ShadowTerm => "shadow_term",
            Output::DepthMap => "depth_map",
            Output::Direction => "direction",
            Output::SampledDirection => "sampled_direction",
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
    /// Texture filtering for this view instead of the scene's: the lab's M and I keys.
    #[serde(default)]
    pub sampling: Option<shadelab_render::scene::Sampling>,
    /// The extra task's PCF switch for this view instead of the task's: with it on, the
    /// shadow coefficient lies between 0 and 1 in the penumbra, which shows whether Task 2.5
    /// scales the light by it or only switches it on and off.
    #[serde(default)]
    pub pcf: Option<bool>,
    /// What this view is judged on, instead of the task's outputs.
    #[serde(default)]
    pub outputs: Option<Vec<Output>>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    pub position: [f64; 3],
    pub target: [f64; 3],
}

/// The unit a comparison's errors are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Unit {
    /// FLIP's perceptual error, 0 (the same) to 1.
    Flip,
    /// The shadow coefficient, 0 (in shadow) to 1 (lit).
    Coefficient,
    /// Distance from the light as a share of its near-to-far range.
    DepthRange,
    /// The angle between two directions.
    Degrees,
    /// A colour channel's displayed value, 0 to 1.
    Display,
    /// Mip levels of a texture.
    Levels,
}

impl Unit {
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Flip => "FLIP",
            Unit::Coefficient => "(shadow coefficient)",
            Unit::DepthRange => "of the light's depth range",
            Unit::Degrees => "°",
            Unit::Display => "(display value)",
            Unit::Levels => "levels",
        }
    }

    /// A value with its unit, as a student reads it.
    pub fn show(self, value: f32) -> String {
        match self {
            Unit::Degrees => format!("{value:.2}°"),
            Unit::DepthRange => format!("{:.2}% of the light's depth range", value * 100.0),
            Unit::Coefficient => format!("{value:.3} of the shadow coefficient"),
            Unit::Flip => format!("FLIP {value:.3}"),
            Unit::Display => format!("{value:.4} of a colour channel ({:.1} 8-bit steps)", value * 255.0),
            Unit::Levels => format!("{value:.2} mip levels"),
        }
    }

    /// The largest error a pixel can have: what a pixel with no value (NaN, or another kind of
    /// pixel than the reference's) counts as.
    pub(crate) fn worst(self) -> f32 {
        match self {
            Unit::Flip | Unit::Coefficient | Unit::DepthRange | Unit::Display => 1.0,
            Unit::Degrees => 180.0,
            Unit::Levels => 16.0,
        }
    }
}

/// When a student's render counts as the reference's, in the output's unit.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// A pixel differs when its error exceeds this...
    pub pixel: f32,
    /// ...and at most this share of the judged pixels may differ...
    pub fraction: f32,
    /// ...and the mean error over them may be at most this.
    pub mean: f32,
}

/// A share as a percentage with no more digits than it has: 0.002 as "0.2".
fn percent(share: f32) -> String {
    let text = format!("{:.3}", f64::from(share) * 100.0);
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

fn default_size() -> [u32; 2] {
    [256, 192]
}

/// A task's points when its manifest (or an older report) gives none.
pub(crate) fn one_point() -> f64 {
    1.0
}

/// Partial credit when the manifest (or an older report) does not say.
pub(crate) fn yes() -> bool {
    true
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

    /// How the task is judged, in Markdown, from the manifest itself: what each view shows,
    /// the tolerance in that quantity's unit, and the parameter ranges a solution may use. The
    /// workbench shows it under the instructions, so the numbers a verdict follows from are the
    /// numbers a student reads.
    pub fn judging(&self) -> String {
        let t = &self.task;
        let mut outputs: Vec<Output> = Vec::new();
        for view in t.views.public.iter().chain(&t.views.hidden) {
            for &o in self.outputs_of(view) {
                if !outputs.contains(&o) {
                    outputs.push(o);
                }
            }
        }
        // A student bundle holds no hidden views, which does not mean the grader has none.
        let more = match t.views.hidden.len() {
            0 => "the grader may add views of its own".to_owned(),
            n => format!("{n} more the grader adds"),
        };
        let mut text = format!(
            "### How this task is judged\n\nYour task's functions are put into the reference (so that other tasks \
             cannot fail this one) and rendered from {} views that Check runs; {more} \
             (other cameras, light angles and scenes). Every view must pass:\n\n",
            t.views.public.len(),
        );
        for output in outputs {
            let tol = t.tolerance(output);
            let unit = output.unit();
            let what = match output {
                Output::Final => "the picture, compared as a person sees it (FLIP, 0 same to 1 opposite)",
                Output::Colour => "the picture's colour values, channel by channel (0 to 1, as displayed)",
                Output::MipLevel => "which mip level each pixel reads, shown by giving every level its own colour",
                // A whole debug view: the lab says what it shows.
                Output::ShadowTerm | Output::DepthMap | Output::Direction => {
                    self.lab().shows(output.view()).unwrap_or("a view this lab does not have")
                }
                Output::SampledDirection => {
                    "what the cube lookup returns, seen through an environment whose colour is its direction"
                }
            };
            text.push_str(&format!(
                "- **{}**: {what}. A pixel differs when it is off by more than {}; at most {}% of the pixels \
                 may differ, and the mean error may be at most {}.\n",
                output.name(),
                unit.show(tol.pixel),
                percent(tol.fraction),
                unit.show(tol.mean),
            ));
        }
        for a in &t.accepts {
            let nominal = a.parameter.get(&self.scene);
            text.push_str(&format!(
                "\n`{}` may be any value from {} to {}{}: the reference is rendered at both ends, and a \
                 pixel anywhere between the two is right.\n",
                a.parameter.name(),
                a.from,
                a.to,
                nominal.map_or(String::new(), |n| format!(" (the scene's is {n})")),
            ));
        }
        let switches: Vec<String> = t
            .views
            .public
            .iter()
            .chain(&t.views.hidden)
            .filter_map(|v| v.sampling)
            .map(|s| match (s.mipmaps, s.anisotropy) {
                (true, 1) => "mipmapping on (M)".to_owned(),
                (true, n) => format!("mipmapping and {n}x anisotropic filtering on (M, I)"),
                (false, _) => "mipmapping off".to_owned(),
            })
            .chain(
                t.views
                    .public
                    .iter()
                    .chain(&t.views.hidden)
                    .filter_map(|v| v.pcf.filter(|&on| on != t.pcf))
                    .map(|on| format!("soft shadows (PCF) {}", if on { "on" } else { "off" })),
            )
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        if !switches.is_empty() {
            text.push_str(&format!("\nSome views have {}.\n", switches.join(", some ")));
        }
        text
    }

    /// What `view` is judged on: its own outputs, or the task's.
    pub fn outputs_of<'a>(&'a self, view: &'a ViewSpec) -> &'a [Output] {
        view.outputs.as_deref().unwrap_or(&self.task.outputs)
    }

    pub fn lab(&self) -> Lab {
        self.scene.lab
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
        let name = path.strip_prefix(tasks_dir).unwrap_or(&path);
        tasks.push(LoadedTask::load(tasks_dir, name)?);
    }
    tasks.sort_by(|a, b| a.task.id.cmp(&b.task.id));
    Ok(tasks)
}

impl LoadedTask {
    /// The manifest `name` of a `tasks/` folder (on disk or in memory, as the browser has a
    /// bundle) with the scenes it names, checked: a task needs functions, outputs and a public
    /// view, every scene must be of one lab, and every output a view that lab draws.
    pub fn load(tasks: &(impl Assets + ?Sized), name: &Path) -> Result<Self, ManifestError> {
        let shown = tasks.show(name);
        let read = |path: &Path| {
            let bytes =
                tasks.read(path).map_err(|e| ManifestError::Read { path: tasks.show(path), message: e.to_string() })?;
            Ok::<_, ManifestError>(String::from_utf8_lossy(&bytes).into_owned())
        };
        let invalid = |message: String| ManifestError::Invalid { path: shown.clone(), message };
        let task: Task = shadelab_render::json::parse(&read(name)?).map_err(|e| invalid(e.to_string()))?;
        if task.functions.is_empty() || task.outputs.is_empty() || task.views.public.is_empty() {
            return Err(invalid("a task needs functions, outputs and at least one public view".into()));
        }
        let scene_at = |relative: &str| -> Result<Scene, String> {
            let path = Path::new(relative);
            let shown = tasks.show(path);
            let bytes =
                tasks.read(path).map_err(|source| SceneError::Read { path: shown.clone(), source }.to_string())?;
            Scene::from_json(shown, &String::from_utf8_lossy(&bytes)).map_err(|e| e.to_string())
        };
        let scene = scene_at(&task.scene).map_err(invalid)?;
        let mut view_scenes = std::collections::HashMap::new();
        for view in task.views.public.iter().chain(&task.views.hidden) {
            if let Some(other) = &view.scene {
                let s = scene_at(other).map_err(|e| invalid(format!("view `{}`: {e}", view.name)))?;
                if s.lab != scene.lab {
                    return Err(invalid(format!(
                        "view `{}`: its scene is of the {} lab, not {}",
                        view.name, s.lab, scene.lab
                    )));
                }
                view_scenes.insert(other.clone(), s);
            }
        }
        let views = task.views.public.iter().chain(&task.views.hidden);
        for output in task.outputs.iter().chain(views.flat_map(|v| v.outputs.iter().flatten())) {
            if scene.lab.draw(output.view()).is_none() {
                return Err(invalid(format!(
                    "output `{}`: the {} lab has no {:?} view to judge it on",
                    output.name(),
                    scene.lab,
                    output.view()
                )));
            }
        }
        Ok(LoadedTask { task, scene, view_scenes, manifest_path: PathBuf::from(shown) })
    }
}
