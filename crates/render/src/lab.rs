//! The labs shadelab teaches, the files a student edits in each, and their compiled programs.

use crate::gpu::Gpu;
use crate::passes::bindings::Layouts;
use crate::passes::{lit, shadow_map};
use crate::shader::{self, CheckedModule, Diagnostic, ShaderSet};
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lab {
    /// Shadow mapping: Tasks 1.1, 2.1–2.5 and the PCF extra.
    Shadow,
}

impl Lab {
    pub const ALL: &[Lab] = &[Lab::Shadow];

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
        }
    }

    /// The files a student edits, relative to the lab's folder.
    pub fn files(self) -> &'static [&'static str] {
        match self {
            Lab::Shadow => &["light.wgsl", "shadow.wgsl"],
        }
    }

    /// Reads this lab's files from a folder laid out like `shaders/`.
    pub fn load(self, root: &Path) -> Result<ShaderSet, Vec<Diagnostic>> {
        ShaderSet::load(root, self.name(), self.files())
    }
}

/// A lab's modules parsed, validated and checked against their passes: CPU work only, so it
/// can run off the UI thread before anything touches the device.
pub struct CheckedPrograms {
    shadow_map: CheckedModule,
    lit: CheckedModule,
}

impl CheckedPrograms {
    /// Checks every module of the lab; diagnostics of all modules are returned together,
    /// each reported once even when two modules share the faulty file.
    pub fn check(set: &ShaderSet) -> Result<Self, Vec<Diagnostic>> {
        let (Some(light), Some(main)) = (set.get("light.wgsl"), set.get("shadow.wgsl")) else {
            let path = set.root.join(&set.lab);
            return Err(vec![Diagnostic::whole_file(&path, shader::Stage::Load, "not a shadow-lab folder".into())]);
        };
        let shadow_map = shader::check(&shadow_map::sources(light), &shadow_map::SPEC);
        let lit = shader::check(&lit::sources(light, main), &lit::SPEC);
        match (shadow_map, lit) {
            (Ok(shadow_map), Ok(lit)) => Ok(Self { shadow_map, lit }),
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

    /// Creates shader modules and pipelines on the device.
    pub fn create(self, gpu: &Gpu, layouts: &Layouts, samples: u32) -> Result<Programs, Vec<Diagnostic>> {
        let shadow_map = shadow_map::ShadowMapPass::new(gpu, layouts, &self.shadow_map).map_err(|d| vec![d])?;
        let lit = lit::LitPass::new(gpu, layouts, self.lit, samples).map_err(|d| vec![d])?;
        Ok(Programs { shadow_map, lit })
    }
}

/// A lab's pipelines, ready to draw.
pub struct Programs {
    pub shadow_map: shadow_map::ShadowMapPass,
    pub lit: lit::LitPass,
}
