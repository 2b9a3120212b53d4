//! Where each [`Parameter`] lies in a scene, and a render request's chosen values of them.

use super::Scene;
use crate::labs::PcfKernel;
use crate::parameter::Parameter;

/// The kernels of [`Parameter::ShadowFilter`]'s values from 1 on (0 is PCF off), in the order
/// of `SHADOW_FILTERS`.
const KERNELS: [PcfKernel; 4] = [PcfKernel::Hardware2x2, PcfKernel::Pcf3x3, PcfKernel::Pcf5x5, PcfKernel::Poisson16];
use std::borrow::Cow;

impl Parameter {
    /// Its value in `scene`, or `None` when the scene has none (no light, or no shadow).
    pub fn get(self, scene: &Scene) -> Option<f64> {
        let light = || scene.light.as_ref();
        Some(match self {
            Parameter::ShadowBias => light()?.shadow.as_ref()?.bias,
            Parameter::ShadowFilter => {
                let shadow = light()?.shadow.as_ref()?;
                let kernel = KERNELS.iter().position(|k| *k == shadow.kernel).unwrap_or(1);
                if shadow.pcf { (kernel + 1) as f64 } else { 0.0 }
            }
            Parameter::ShadowMapSize => f64::from(light()?.shadow.as_ref()?.map_size),
            Parameter::LightHeight => light()?.position[1],
            Parameter::LightOrbit => light()?.orbit_deg_per_s,
            Parameter::Anisotropy => f64::from(scene.texture.as_ref()?.sampling.anisotropy),
            Parameter::TextureSize => f64::from(scene.texture.as_ref()?.size?),
            Parameter::NormalStrength => scene.texture.as_ref()?.normal_strength?,
        })
    }

    /// Sets it in `scene` to `value` as given (a manifest's range ends are used as written;
    /// [`Tuning::set`] keeps a chosen value in [`Parameter::range`]); `None` when the scene has
    /// no such parameter.
    pub fn set(self, scene: &mut Scene, value: f64) -> Option<()> {
        let light = &mut scene.light;
        match self {
            Parameter::ShadowBias => light.as_mut()?.shadow.as_mut()?.bias = value,
            Parameter::ShadowFilter => {
                let shadow = light.as_mut()?.shadow.as_mut()?;
                shadow.pcf = value >= 0.5;
                if let Some(kernel) = KERNELS.get((value.round() as usize).max(1) - 1) {
                    shadow.kernel = *kernel;
                }
            }
            Parameter::ShadowMapSize => light.as_mut()?.shadow.as_mut()?.map_size = value as u32,
            Parameter::LightHeight => light.as_mut()?.position[1] = value,
            Parameter::LightOrbit => light.as_mut()?.orbit_deg_per_s = value,
            Parameter::Anisotropy => scene.texture.as_mut()?.sampling.anisotropy = value as u16,
            Parameter::TextureSize => scene.texture.as_mut()?.size = Some(value as u32),
            Parameter::NormalStrength => scene.texture.as_mut()?.normal_strength = Some(value),
        }
        Some(())
    }

    /// `scene` with the parameter set to `value` (see [`Parameter::set`]).
    pub fn apply(self, scene: &Scene, value: f64) -> Option<Scene> {
        let mut scene = scene.clone();
        self.set(&mut scene, value)?;
        Some(scene)
    }
}

/// Values chosen for some of a scene's parameters, the rest left as the scene has them: what a
/// render request carries so that both pictures of a pair are drawn with the same ones.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tuning(Vec<(Parameter, f64)>);

impl Tuning {
    /// The value chosen for `parameter`, if one is.
    pub fn get(&self, parameter: Parameter) -> Option<f64> {
        self.0.iter().find(|(p, _)| *p == parameter).map(|(_, v)| *v)
    }

    /// Chooses `value` for `parameter` (the value of its range nearest it).
    pub fn set(&mut self, parameter: Parameter, value: f64) {
        let value = parameter.range().clamp(value);
        match self.0.iter_mut().find(|(p, _)| *p == parameter) {
            Some((_, v)) => *v = value,
            None => self.0.push((parameter, value)),
        }
    }

    /// Leaves `parameter` at the scene's own value.
    pub fn unset(&mut self, parameter: Parameter) {
        self.0.retain(|(p, _)| *p != parameter);
    }

    /// Whether nothing is chosen: the scene's own values.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The chosen values and their parameters.
    pub fn iter(&self) -> impl Iterator<Item = (Parameter, f64)> + '_ {
        self.0.iter().copied()
    }

    /// `scene` with the chosen values (a parameter it lacks is left out).
    pub fn applied<'a>(&self, scene: &'a Scene) -> Cow<'a, Scene> {
        if self.0.is_empty() {
            return Cow::Borrowed(scene);
        }
        let mut tuned = scene.clone();
        for (parameter, value) in self.iter() {
            let _ = parameter.set(&mut tuned, value);
        }
        Cow::Owned(tuned)
    }
}
