//! The kernels percentage-closer filtering may run: the lab's own `shadow_coefficient_pcf`
//! (the extra task, 3x3), or one of the framework's put in its place, on both sides of a pair,
//! to show what a filter costs and how it looks (the workbench's shadow filter, the sweep).

use crate::shader::{ShaderSet, SourceFile, items, splice};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PcfKernel {
    /// The lab's own function: 3x3 compares one texel apart.
    #[default]
    Pcf3x3,
    /// One compare through a linearly filtering comparison sampler, which blends the 0/1
    /// results of the four nearest texels.
    Hardware2x2,
    /// 25 compares one texel apart.
    Pcf5x5,
    /// 16 compares at Poisson-disk offsets within 1.5 texels.
    Poisson16,
}

impl PcfKernel {
    /// The `shadow_coefficient_pcf` put into the code, unless it is the code's own.
    fn source(self) -> Option<&'static str> {
        match self {
            PcfKernel::Pcf3x3 => None,
            PcfKernel::Hardware2x2 => Some(include_str!("kernels/hardware2x2.wgsl")),
            PcfKernel::Pcf5x5 => Some(include_str!("kernels/pcf5x5.wgsl")),
            PcfKernel::Poisson16 => Some(include_str!("kernels/poisson16.wgsl")),
        }
    }

    /// Whether it is the code's own function.
    pub fn is_the_labs(&self) -> bool {
        self.source().is_none()
    }

    /// Every kernel, the lab's first.
    pub const ALL: [PcfKernel; 4] =
        [PcfKernel::Pcf3x3, PcfKernel::Hardware2x2, PcfKernel::Pcf5x5, PcfKernel::Poisson16];

    /// Whether the comparison sampler filters linearly for it.
    pub fn linear_compare(self) -> bool {
        self == PcfKernel::Hardware2x2
    }

    /// `set` with this kernel as its `shadow_coefficient_pcf` (the set itself for the lab's).
    pub fn put_into(self, set: &ShaderSet) -> Result<ShaderSet, String> {
        let Some(kernel) = self.source() else { return Ok(set.clone()) };
        const FUNCTION: &str = "shadow_coefficient_pcf";
        let declares = |f: &SourceFile| items(&f.text).iter().any(|i| i.name == FUNCTION);
        if !set.files().iter().any(|f| declares(f)) {
            return Err(format!("no file declares {FUNCTION}, which the filter replaces"));
        }
        let files = set
            .files()
            .iter()
            .map(|f| {
                if !declares(f) {
                    return Ok(Arc::clone(f));
                }
                let text = splice(&f.text, kernel, &[FUNCTION]).map_err(|e| format!("{}: {e}", f.path.display()))?;
                Ok(Arc::new(SourceFile { path: f.path.clone(), text, kind: f.kind }))
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(ShaderSet::from_files(&set.root, &set.lab, files))
    }
}
