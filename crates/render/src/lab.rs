//! The labs shadelab teaches, the files a student edits in each, and their compiled programs.

use crate::gpu::Gpu;
use crate::passes::bindings::{self, Layouts};
use crate::passes::mesh_pass::MeshPass;
use crate::passes::{environment, lit, shadow_map, textured};
use crate::shader::{self, Binding, CheckedModule, Diagnostic, ShaderSet, SourceFile};
use std::path::Path;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lab {
    /// Shadow mapping: Tasks 1.1, 2.1–2.5 and the PCF extra.
    Shadow,
    /// Environment mapping: Tasks 3.1–3.3.
    Envmap,
    /// The texture-filtering demonstration: no student code, the renderer's own shader.
    Filtering,
}

impl Lab {
    pub const ALL: &[Lab] = &[Lab::Shadow, Lab::Envmap, Lab::Filtering];

    pub fn from_name(name: &str) -> Result<Self, String> {
        Self::ALL.iter().copied().find(|lab| lab.name() == name).ok_or_else(|| {
            let known: Vec<_> = Self::ALL.iter().map(|l| l.name()).collect();
            format!("unknown lab `{name}` (known: {})", known.join(", "))
        })
    }

    /// The folder under `shaders/` and `solutions/`.
    pub fn name(self) -> &'static str {
        match self {
            Lab::Shadow => "shadow",
            Lab::Envmap => "envmap",
            Lab::Filtering => "filtering",
        }
    }

    /// The files a student edits, relative to the lab's folder.
    pub fn files(self) -> &'static [&'static str] {
        match self {
            Lab::Shadow => &["light.wgsl", "shadow.wgsl"],
            Lab::Envmap => &["envmap.wgsl"],
            Lab::Filtering => &[],
        }
    }

    /// What the lab's main pass binds in group 0 (and the object in group 1).
    pub fn main_pass_bindings(self) -> &'static [Binding] {
        match self {
            Lab::Shadow => bindings::LIT,
            Lab::Envmap => bindings::ENVIRONMENT,
            Lab::Filtering => bindings::TEXTURED,
        }
    }

    /// The renderer's own files composed into this lab's modules (the shared types, the entry
    /// points of the debug views): every name they declare is the lab's, never a student's.
    pub fn framework_files(self) -> Vec<Arc<SourceFile>> {
        let blank =
            |name: &str| Arc::new(SourceFile { path: name.into(), text: String::new(), kind: shader::SourceKind::Lab });
        let modules = match self {
            Lab::Shadow => {
                let (light, main) = (blank("light.wgsl"), blank("shadow.wgsl"));
                vec![shadow_map::sources(&light), lit::sources(&light, &main)]
            }
            Lab::Envmap => vec![environment::sources(&blank("envmap.wgsl"))],
            Lab::Filtering => vec![textured::sources()],
        };
        let mut files: Vec<Arc<SourceFile>> = Vec::new();
        for file in modules.into_iter().flatten().filter(|f| f.kind == shader::SourceKind::Framework) {
            if !files.iter().any(|f| f.path == file.path) {
                files.push(file);
            }
        }
        files
    }

    /// Reads this lab's files from a folder laid out like `shaders/`.
    pub fn load(self, root: &Path) -> Result<ShaderSet, Vec<Diagnostic>> {
        ShaderSet::load(root, self.name(), self.files())
    }
}

/// A lab's modules parsed, validated and checked against their passes: CPU work only, so it
/// can run off the UI thread before anything touches the device.
#[allow(clippy::large_enum_variant, reason = "one exists per reload; boxing buys nothing")]
pub enum CheckedPrograms {
    Shadow { shadow_map: CheckedModule, lit: CheckedModule },
    Envmap { main: CheckedModule },
    Filtering { main: CheckedModule },
}

impl CheckedPrograms {
    /// Checks every module of the set's lab; diagnostics of all modules are returned
    /// together, each once even when two modules share the faulty file.
    pub fn check(set: &ShaderSet) -> Result<Self, Vec<Diagnostic>> {
        let folder = set.root.join(&set.lab);
        let not_a_lab = |message: String| vec![Diagnostic::whole_file(&folder, shader::Stage::Load, message)];
        let file = |name: &str| set.get(name).ok_or_else(|| not_a_lab(format!("no {name} in this folder")));
        match Lab::from_name(&set.lab).map_err(not_a_lab)? {
            Lab::Shadow => {
                let (light, main) = (file("light.wgsl")?, file("shadow.wgsl")?);
                let shadow_map = shader::check(&shadow_map::sources(light), &shadow_map::SPEC);
                let lit = shader::check(&lit::sources(light, main), &lit::SPEC);
                match (shadow_map, lit) {
                    (Ok(shadow_map), Ok(lit)) => Ok(Self::Shadow { shadow_map, lit }),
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
            Lab::Envmap => {
                let main = shader::check(&environment::sources(file("envmap.wgsl")?), &environment::SPEC)?;
                Ok(Self::Envmap { main })
            }
            Lab::Filtering => Ok(Self::Filtering { main: shader::check(&textured::sources(), &textured::SPEC)? }),
        }
    }

    /// Creates shader modules and pipelines on the device.
    pub fn create(self, gpu: &Gpu, layouts: &Layouts, samples: u32) -> Result<Programs, Vec<Diagnostic>> {
        let one = |d| vec![d];
        Ok(match self {
            Self::Shadow { shadow_map, lit } => Programs::Shadow {
                shadow_map: shadow_map::ShadowMapPass::new(gpu, layouts, &shadow_map).map_err(one)?,
                main: MeshPass::new(gpu, layouts, lit, "main", lit::ENTRY_POINTS, samples).map_err(one)?,
            },
            Self::Envmap { main } => Programs::Envmap {
                main: MeshPass::new(gpu, layouts, main, "environment", environment::ENTRY_POINTS, samples)
                    .map_err(one)?,
            },
            Self::Filtering { main } => Programs::Filtering {
                main: MeshPass::new(gpu, layouts, main, "textured", textured::ENTRY_POINTS, samples).map_err(one)?,
            },
        })
    }
}

/// A lab's pipelines, ready to draw.
pub enum Programs {
    Shadow { shadow_map: shadow_map::ShadowMapPass, main: MeshPass },
    Envmap { main: MeshPass },
    Filtering { main: MeshPass },
}

impl Programs {
    pub fn main(&mut self) -> &mut MeshPass {
        match self {
            Programs::Shadow { main, .. } | Programs::Envmap { main } | Programs::Filtering { main } => main,
        }
    }

    /// The fragment entry point of the main pass for the final image.
    pub fn final_entry(&self) -> &'static str {
        match self {
            Programs::Shadow { .. } => lit::ENTRY_POINTS.1,
            Programs::Envmap { .. } => environment::ENTRY_POINTS.1,
            Programs::Filtering { .. } => textured::ENTRY_POINTS.1,
        }
    }
}
