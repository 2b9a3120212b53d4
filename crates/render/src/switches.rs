//! The lab's switches as a workbench holds them (the original lab's keys: P, T, M, I, and the
//! mip-level colours): one type for the native workbench and the page, so a switch means the
//! same in both and reaches the renderer the same way.

use crate::labs::{Control, Lab};
use crate::request::RenderRequest;
use crate::scene::{InvalidSampling, Sampling};
use crate::view::View;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Switches {
    /// 3x3 percentage-closer filtering (P).
    pub pcf: bool,
    /// What is drawn: the final image or one of the lab's views (T shows the depth map).
    pub view: View,
    /// Mipmapping (M) and anisotropy (I) of the lab's texture.
    pub sampling: Sampling,
    /// Each mip level in its own colour.
    pub mip_debug: bool,
}

impl Switches {
    /// Whether `control` is on.
    pub fn is_on(&self, control: Control) -> bool {
        match control {
            Control::Pcf => self.pcf,
            Control::DepthMap => self.view == View::DepthMap,
            Control::Mipmaps => self.sampling.mipmaps,
            Control::Anisotropy => self.sampling.anisotropy > 1,
            Control::MipLevelColours => self.mip_debug,
        }
    }

    /// Flips `control`; what the user should be told, when the flip did something else
    /// (anisotropy cannot be on without mipmaps, so mipmaps off turns it off, and anisotropy
    /// on without mipmaps is refused).
    pub fn toggle(&mut self, control: Control) -> Option<String> {
        match control {
            Control::Pcf => self.pcf = !self.pcf,
            Control::DepthMap => self.view = if self.view == View::DepthMap { View::Final } else { View::DepthMap },
            Control::Mipmaps => {
                return self.set_sampling(Sampling { mipmaps: !self.sampling.mipmaps, ..self.sampling });
            }
            Control::Anisotropy => {
                let anisotropy = if self.sampling.anisotropy > 1 { 1 } else { 16 };
                return self.set_sampling(Sampling { anisotropy, ..self.sampling });
            }
            Control::MipLevelColours => self.mip_debug = !self.mip_debug,
        }
        None
    }

    /// Takes `next` if it is valid; see [`Switches::toggle`].
    pub fn set_sampling(&mut self, next: Sampling) -> Option<String> {
        match next.validate() {
            Ok(()) => {
                self.sampling = next;
                None
            }
            Err(InvalidSampling::AnisotropyWithoutMipmaps(_)) if !next.mipmaps => {
                self.sampling = Sampling { mipmaps: false, anisotropy: 1 };
                Some("mipmapping off: anisotropic filtering switched off too (it needs all filters linear)".into())
            }
            Err(e) => Some(e.to_string()),
        }
    }

    /// Sets in `request` what the switches of `lab` decide; a switch the lab does not have
    /// leaves the scene's setting.
    pub fn apply(&self, lab: Lab, request: &mut RenderRequest) {
        if lab.has_control(Control::Pcf) {
            request.pcf = Some(self.pcf);
        }
        if lab.draw(self.view).is_some() {
            request.view = self.view;
        }
        if lab.has_control(Control::Mipmaps) || lab.has_control(Control::Anisotropy) {
            request.sampling = Some(self.sampling);
        }
        request.mip_debug = self.mip_debug && lab.has_control(Control::MipLevelColours);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anisotropy_needs_mipmaps_and_goes_with_them() {
        let mut s = Switches::default();
        assert!(s.toggle(Control::Anisotropy).is_some(), "refused without mipmaps");
        assert!(!s.is_on(Control::Anisotropy));
        assert_eq!(s.toggle(Control::Mipmaps), None);
        assert_eq!(s.toggle(Control::Anisotropy), None);
        assert!(s.is_on(Control::Mipmaps) && s.is_on(Control::Anisotropy));
        assert!(s.toggle(Control::Mipmaps).is_some(), "mipmaps off says anisotropy went too");
        assert_eq!(s.sampling, Sampling { mipmaps: false, anisotropy: 1 });
    }

    #[test]
    fn a_lab_takes_only_its_own_switches() {
        let shadow = Lab::from_name("shadow").unwrap();
        let envmap = Lab::from_name("envmap").unwrap();
        let s = Switches {
            pcf: true,
            view: View::DepthMap,
            sampling: Sampling { mipmaps: true, anisotropy: 1 },
            mip_debug: true,
        };
        let scene_request = |lab: Lab| {
            let scene =
                crate::Scene::load(&crate::workspace_root().join("tasks/scenes").join(format!("{}.json", lab.name())))
                    .unwrap();
            RenderRequest::new(&scene, 8, 8, 0.0)
        };
        let mut r = scene_request(shadow);
        s.apply(shadow, &mut r);
        assert_eq!((r.pcf, r.view, r.sampling, r.mip_debug), (Some(true), View::DepthMap, None, false));
        let mut r = scene_request(envmap);
        s.apply(envmap, &mut r);
        assert_eq!((r.pcf, r.view, r.sampling.map(|s| s.mipmaps)), (None, View::Final, Some(true)));
    }
}
