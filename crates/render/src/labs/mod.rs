//! The labs shadelab teaches, each described once, in a folder of its own next to the WGSL
//! the renderer adds to it.
//!
//! A [`LabSpec`] says everything the renderer, the plan, the grader, the workbench and the
//! fuzzer need to know about a lab: the files a student edits, the shader modules they are
//! composed into, what each pass binds (and so which resources the lab needs: a light and its
//! shadow map, an image or a cube map), the debug views and the switches the workbench shows.
//! Nothing outside this module matches on a lab.
//!
//! To add a lab: write `labs/<name>/mod.rs` with a `pub const LAB: LabSpec` (and its WGSL
//! beside it), and add one line to [`Lab::ALL`].

mod envmap;
mod filtering;
mod normalmap;
mod shadow;

/// The colour of the shadow-term view where a surface faces away from the light: neither lit nor
/// shadowed, so not judged.
pub use shadow::DONT_CARE as SHADOW_TERM_DONT_CARE;
pub use shadow::PcfKernel;

use crate::gpu::Gpu;
use crate::inspect::value::Value;
use crate::parameter::Parameter;
use crate::passes::ColourTarget;
use crate::passes::bindings::Layouts;
use crate::passes::inspect::{self as inspect_pass, InspectPass};
use crate::passes::mesh_pass::MeshPass;
use crate::passes::shadow_map::ShadowMapPass;
use crate::shader::{
    self, Binding, BindingKind, CheckedModule, Diagnostic, ModuleSpec, Resource, ShaderSet, Source, SourceFile,
};
use crate::view::View;
use std::cell::OnceCell;
use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// A lab, described once.
#[derive(Debug)]
pub struct LabSpec {
    /// The folder under `shaders/` and `solutions/`, and the `lab` of its scenes.
    pub name: &'static str,
    /// The files a student edits, relative to the lab's folder.
    pub files: &'static [&'static str],
    /// The scene under `tasks/scenes/` the lab is first shown (and fuzzed) in.
    pub scene: &'static str,
    /// The pass that draws the shadow casters into the light's depth map, for labs whose light
    /// casts shadows.
    pub shadow_pass: Option<Module>,
    /// The pass that draws the scene from the camera.
    pub main_pass: Module,
    /// The main pass's vertex entry point and the fragment entry point of the final image.
    pub entry_points: (&'static str, &'static str),
    /// The views besides the final image.
    pub views: &'static [LabView],
    /// The switches the workbench shows for this lab, in order.
    pub controls: &'static [Control],
    /// The scene's numbers the workbench's parameters panel turns for this lab, in order.
    pub parameters: &'static [Parameter],
    /// The pixel inspector, for labs with tasks to inspect.
    pub inspector: Option<Inspector>,
}

/// A lab's pixel inspector: a file composed after the main pass's sources (and the probe
/// buffer's, `passes/inspect/probe.wgsl`) whose `fs_inspect` calls the task functions on the
/// fragment at the probed pixel and writes `probe.values[i]` for each of `values`, in order.
#[derive(Debug)]
pub struct Inspector {
    pub source: Source,
    /// The main pass's table and the probe buffer ([`crate::passes::bindings::with_probe`]).
    pub bindings: &'static [Binding],
    pub values: &'static [Value],
}

/// One shader module: what its pass requires of it and the files it is composed from.
#[derive(Debug)]
pub struct Module {
    pub spec: ModuleSpec,
    pub sources: &'static [Source],
}

/// A view besides the final image: how it is drawn and what it shows.
#[derive(Debug)]
pub struct LabView {
    pub view: View,
    pub draw: Draw,
    /// What a pixel of it is, for the instructions' "how this task is judged".
    pub shows: &'static str,
}

/// How a view is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Draw {
    /// The main pass with this fragment entry point (which calls the student's functions).
    Fragment(&'static str),
    /// The light's depth map drawn over the viewport.
    LightDepthMap,
}

/// A switch of the workbench, with the key the original lab used for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Control {
    /// 3x3 percentage-closer filtering of the shadow.
    Pcf,
    /// Shows the light's depth map instead of the scene.
    DepthMap,
    /// Trilinear mipmapping of the lab's texture.
    Mipmaps,
    /// 16x anisotropic filtering (needs mipmaps).
    Anisotropy,
    /// Each mip level in a solid colour, to see which one is read.
    MipLevelColours,
}

impl Control {
    /// The key that toggles it, as the original lab had it.
    pub fn key(self) -> Option<&'static str> {
        match self {
            Control::Pcf => Some("P"),
            Control::DepthMap => Some("T"),
            Control::Mipmaps => Some("M"),
            Control::Anisotropy => Some("I"),
            Control::MipLevelColours => None,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Control::Pcf => "PCF (P)",
            Control::DepthMap => "Depth map (T)",
            Control::Mipmaps => "Mipmaps (M)",
            Control::Anisotropy => "Anisotropic 16x (I)",
            Control::MipLevelColours => "Colour mip levels",
        }
    }
}

/// What a lab samples besides its light.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureKind {
    Image,
    Cube,
}

/// A lab: a handle to its description, compared, hashed and (de)serialised by name.
#[derive(Clone, Copy)]
pub struct Lab(&'static LabSpec);

/// A name that is no lab's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown lab `{name}` (known: {})", known_names())]
pub struct UnknownLab {
    pub name: String,
}

fn known_names() -> String {
    Lab::ALL.iter().map(|l| l.name()).collect::<Vec<_>>().join(", ")
}

impl Lab {
    /// Every lab, in the order the workbench lists them; the first is the default.
    pub const ALL: &[Lab] = &[Lab(&shadow::LAB), Lab(&envmap::LAB), Lab(&filtering::LAB), Lab(&normalmap::LAB)];

    pub fn from_name(name: &str) -> Result<Self, UnknownLab> {
        Self::ALL.iter().copied().find(|lab| lab.name() == name).ok_or_else(|| UnknownLab { name: name.to_owned() })
    }

    pub fn name(self) -> &'static str {
        self.0.name
    }

    pub fn files(self) -> &'static [&'static str] {
        self.0.files
    }

    /// The lab's description.
    pub fn spec(self) -> &'static LabSpec {
        self.0
    }

    /// What the main pass binds in group 0 (and the object in group 1).
    pub fn main_pass_bindings(self) -> &'static [Binding] {
        self.0.main_pass.spec.bindings
    }

    /// Whether the lab's light casts shadows (and so a shadow map is drawn).
    pub fn has_shadow_map(self) -> bool {
        self.0.shadow_pass.is_some()
    }

    /// Whether the main pass binds `resource`.
    pub fn binds(self, resource: Resource) -> bool {
        self.main_pass_bindings().iter().any(|b| b.resource == resource)
    }

    /// The texture the lab samples, from the type of the slot it binds it at.
    pub fn texture(self) -> Option<TextureKind> {
        self.main_pass_bindings().iter().find(|b| b.resource == Resource::Texture).map(|b| match b.kind {
            BindingKind::TextureCube => TextureKind::Cube,
            _ => TextureKind::Image,
        })
    }

    /// How `view` is drawn in this lab, or `None` when the lab has no such view.
    pub fn draw(self, view: View) -> Option<Draw> {
        match view {
            View::Final => Some(Draw::Fragment(self.0.entry_points.1)),
            _ => self.0.views.iter().find(|v| v.view == view).map(|v| v.draw),
        }
    }

    /// What `view` shows in this lab, where it is one of the lab's debug views.
    pub fn shows(self, view: View) -> Option<&'static str> {
        self.0.views.iter().find(|v| v.view == view).map(|v| v.shows)
    }

    /// What the lab's pixel inspector shows, in task order (none for a lab without one).
    pub fn inspector_values(self) -> &'static [Value] {
        self.0.inspector.as_ref().map_or(&[], |i| i.values)
    }

    pub fn has_control(self, control: Control) -> bool {
        self.0.controls.contains(&control)
    }

    /// The scene's numbers the workbench lets a student turn in this lab.
    pub fn parameters(self) -> &'static [Parameter] {
        self.0.parameters
    }

    /// The renderer's own files composed into this lab's modules (the shared types, the entry
    /// points of the debug views): every name they declare is the lab's, never a student's.
    pub fn framework_files(self) -> Vec<Arc<SourceFile>> {
        let mut files: Vec<Arc<SourceFile>> = Vec::new();
        for source in self.modules().flat_map(|m| m.sources).chain(self.inspector_sources()) {
            if let Source::Framework { path, text } = *source
                && !files.iter().any(|f| f.path == Path::new(path))
            {
                files.push(SourceFile::framework(path, text));
            }
        }
        files
    }

    fn modules(self) -> impl Iterator<Item = &'static Module> {
        self.0.shadow_pass.iter().chain([&self.0.main_pass])
    }

    /// The inspector's module: the main pass's sources, the probe buffer's and the lab's
    /// inspector file.
    fn inspector_sources(self) -> impl Iterator<Item = &'static Source> {
        let inspector = self.0.inspector.as_ref();
        let main = inspector.map(|_| self.0.main_pass.sources).unwrap_or_default();
        main.iter().chain(inspector.map(|_| &inspect_pass::PROBE)).chain(inspector.map(|i| &i.source))
    }

    /// Reads this lab's files from a folder laid out like `shaders/`.
    pub fn load(self, root: &Path) -> Result<ShaderSet, Vec<Diagnostic>> {
        ShaderSet::load(root, self.name(), self.files())
    }

    /// Checks every module of the lab composed from `set`: CPU work only, so it can run off the
    /// UI thread before anything touches the device. Diagnostics of all modules come together,
    /// each once even when two modules share the faulty file.
    pub fn check(self, set: &ShaderSet) -> Result<CheckedLab, Vec<Diagnostic>> {
        let folder = set.root.join(&set.lab);
        let not_this_lab = |message: String| vec![Diagnostic::whole_file(&folder, shader::Stage::Load, message)];
        if set.lab != self.name() {
            return Err(not_this_lab(format!("these are the {} lab's files, not the {} lab's", set.lab, self.name())));
        }
        let compose =
            |sources: &mut dyn Iterator<Item = &'static Source>| -> Result<Vec<Arc<SourceFile>>, Vec<Diagnostic>> {
                sources
                    .map(|source| match *source {
                        Source::Student(name) => {
                            set.get(name).cloned().ok_or_else(|| not_this_lab(format!("no {name} in this folder")))
                        }
                        Source::Framework { path, text } => Ok(SourceFile::framework(path, text)),
                    })
                    .collect()
            };
        let check = |module: &Module| shader::check(&compose(&mut module.sources.iter())?, &module.spec);
        let shadow_map = self.0.shadow_pass.as_ref().map(check).transpose();
        let main = check(&self.0.main_pass);
        match (shadow_map, main) {
            (Ok(shadow_map), Ok(main)) => {
                // The inspector is checked with the rest, so a save costs one check; its
                // failure leaves the picture drawing and is reported when it is asked for.
                let inspector = self.0.inspector.as_ref().map(|inspector| {
                    let spec = ModuleSpec {
                        label: "inspector",
                        // The vertex stage is the main pass's, checked there.
                        entry_points: &[
                            (naga::ShaderStage::Fragment, inspect_pass::DEPTH_ENTRY),
                            (naga::ShaderStage::Fragment, inspect_pass::VALUES_ENTRY),
                        ],
                        bindings: inspector.bindings,
                    };
                    shader::check(&compose(&mut self.inspector_sources())?, &spec)
                });
                Ok(CheckedLab { lab: self, shadow_map, main, inspector })
            }
            (a, b) => {
                let mut all: Vec<Diagnostic> = Vec::new();
                for d in a.err().into_iter().chain(b.err()).flatten() {
                    if !all.contains(&d) {
                        all.push(d);
                    }
                }
                Err(all)
            }
        }
    }
}

impl PartialEq for Lab {
    fn eq(&self, other: &Self) -> bool {
        self.0.name == other.0.name
    }
}

impl Eq for Lab {}

impl std::hash::Hash for Lab {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.name.hash(state);
    }
}

impl fmt::Debug for Lab {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Lab({})", self.0.name)
    }
}

impl fmt::Display for Lab {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.0.name)
    }
}

impl serde::Serialize for Lab {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.0.name)
    }
}

impl<'de> serde::Deserialize<'de> for Lab {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let name = String::deserialize(deserializer)?;
        Lab::from_name(&name).map_err(serde::de::Error::custom)
    }
}

/// A lab's modules parsed, validated and checked against their passes.
pub struct CheckedLab {
    lab: Lab,
    shadow_map: Option<CheckedModule>,
    main: CheckedModule,
    /// Present when the lab has an inspector.
    inspector: Option<Result<CheckedModule, Vec<Diagnostic>>>,
}

impl CheckedLab {
    pub fn lab(&self) -> Lab {
        self.lab
    }

    /// Creates shader modules and pipelines on the device.
    pub fn create(
        self,
        gpu: &Gpu,
        layouts: &Layouts,
        samples: u32,
        colour: ColourTarget,
    ) -> Result<Programs, Vec<Diagnostic>> {
        let one = |d| vec![d];
        let spec = self.lab.0;
        let shadow_map = self.shadow_map.map(|m| ShadowMapPass::new(gpu, layouts, &m).map_err(one)).transpose()?;
        let main =
            MeshPass::new(gpu, layouts, self.main, spec.main_pass.spec.label, spec.entry_points, samples, colour)
                .map_err(one)?;
        let inspector = self.inspector.map(|checked| InspectorModule { checked, pass: OnceCell::new() });
        Ok(Programs { shadow_map, main, inspector, colour })
    }
}

/// A lab's pipelines, ready to draw.
pub struct Programs {
    /// Present exactly when the lab has a shadow pass.
    pub shadow_map: Option<ShadowMapPass>,
    pub main: MeshPass,
    /// Present when the lab has an inspector.
    inspector: Option<InspectorModule>,
    /// What the main pass and the inspector draw into.
    colour: ColourTarget,
}

/// The inspector's module, checked; its pipelines are made at the first inspection, since
/// most frames never need them.
pub struct InspectorModule {
    /// Refused when the inspector cannot be composed with these shaders (a name of the
    /// student's clashes with the inspector's, say); the picture draws all the same.
    checked: Result<CheckedModule, Vec<Diagnostic>>,
    pass: OnceCell<Result<InspectPass, Diagnostic>>,
}

impl Programs {
    /// The inspector's pass, made now if it was not yet.
    pub fn inspector(&self, gpu: &Gpu, layouts: &Layouts, vertex_entry: &str) -> Result<&InspectPass, InspectorError> {
        let module = self.inspector.as_ref().ok_or(InspectorError::NotInThisLab)?;
        let checked = module.checked.as_ref().map_err(|d| InspectorError::Refused(d.clone()))?;
        module
            .pass
            .get_or_init(|| InspectPass::new(gpu, layouts, checked, vertex_entry, self.colour))
            .as_ref()
            .map_err(|d| InspectorError::Refused(vec![d.clone()]))
    }
}

/// Why a lab's inspector cannot run.
#[derive(Clone, Debug, thiserror::Error)]
pub enum InspectorError {
    #[error("this lab has no pixel inspector")]
    NotInThisLab,
    #[error("the inspector cannot be built with these shaders: {}", .0.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("; "))]
    Refused(Vec<Diagnostic>),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every lab's description holds together: names are unique, every student file is
    /// composed into a module, every entry point a view draws is one its module must have.
    #[test]
    fn every_lab_description_is_consistent() {
        for (i, lab) in Lab::ALL.iter().enumerate() {
            assert!(Lab::ALL[..i].iter().all(|l| l.name() != lab.name()), "{lab}: named twice");
            assert_eq!(Lab::from_name(lab.name()), Ok(*lab));
            for file in lab.files() {
                let used = lab.modules().flat_map(|m| m.sources).any(|s| matches!(s, Source::Student(f) if f == file));
                assert!(used, "{lab}: {file} is in no module");
            }
            let fragments = &lab.0.main_pass.spec.entry_points;
            let has = |stage, name: &str| fragments.iter().any(|&(s, n)| s == stage && n == name);
            assert!(has(naga::ShaderStage::Vertex, lab.0.entry_points.0), "{lab}: vertex entry point");
            for view in View::ALL {
                if let Some(Draw::Fragment(entry)) = lab.draw(view) {
                    assert!(has(naga::ShaderStage::Fragment, entry), "{lab}: {view:?} draws {entry}");
                }
                if lab.draw(view) == Some(Draw::LightDepthMap) {
                    assert!(lab.has_shadow_map(), "{lab}: {view:?} shows a depth map it does not draw");
                }
            }
            assert_eq!(lab.has_shadow_map(), lab.binds(Resource::ShadowMap), "{lab}: the map is drawn and bound");
            if let Some(inspector) = &lab.0.inspector {
                let main = lab.main_pass_bindings();
                assert_eq!(
                    &inspector.bindings[..main.len()],
                    main,
                    "{lab}: the inspector binds what the main pass does"
                );
                assert_eq!(
                    &inspector.bindings[main.len()..],
                    &[crate::passes::bindings::PROBE],
                    "{lab}: and its buffer"
                );
            }
        }
        assert!(Lab::ALL.iter().all(|lab| Lab::from_name("nope").unwrap_err().to_string().contains(lab.name())));
    }
}
