//! The views a student saves, and how they are kept between runs, as JSON: natively in a file
//! beside the student's folder, in the page in the browser's storage. Each driver writes what
//! [`crate::Effect::KeepViews`] gives it and hands back what it read at the start as
//! [`crate::Event::ViewsKept`].

use crate::FlyCamera;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use shadelab_render::scene::Sampling;
use shadelab_render::{Lab, Parameter, Tuning};

/// A view the student saved: where the camera stood, the animation's time, the parameters
/// and the texture's filtering.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedView {
    pub name: String,
    pub camera: FlyCamera,
    pub time: f64,
    pub tuning: Tuning,
    pub sampling: Sampling,
    /// Percentage-closer filtering (P), the shadow filter's on and off.
    pub pcf: bool,
}

/// One saved view as written.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Kept {
    lab: String,
    name: String,
    position: [f64; 3],
    yaw: f64,
    pitch: f64,
    time: f64,
    tuning: Vec<(Parameter, f64)>,
    sampling: Sampling,
    pcf: bool,
}

/// The views as their file holds them.
pub fn to_json(views: &[(Lab, SavedView)]) -> String {
    let kept: Vec<Kept> = views
        .iter()
        .map(|(lab, v)| Kept {
            lab: lab.name().to_owned(),
            name: v.name.clone(),
            position: v.camera.position.into(),
            yaw: v.camera.yaw,
            pitch: v.camera.pitch,
            time: v.time,
            tuning: v.tuning.iter().collect(),
            sampling: v.sampling,
            pcf: v.pcf,
        })
        .collect();
    serde_json::to_string_pretty(&kept).expect("views are plain data")
}

/// The views a file holds; those of labs this workbench does not have are left out (a file
/// from a later version). A file that is not such a list is refused, saying why.
pub fn from_json(text: &str) -> Result<Vec<(Lab, SavedView)>, String> {
    let kept: Vec<Kept> = serde_json::from_str(text).map_err(|e| format!("the saved views cannot be read: {e}"))?;
    Ok(kept
        .into_iter()
        .filter_map(|k| {
            let lab = Lab::from_name(&k.lab).ok()?;
            let mut tuning = Tuning::default();
            for (parameter, value) in k.tuning.into_iter().filter(|(_, v)| v.is_finite()) {
                tuning.set(parameter, value);
            }
            let position = DVec3::from(k.position);
            let finite = position.is_finite() && k.yaw.is_finite() && k.pitch.is_finite() && k.time.is_finite();
            let camera = FlyCamera::posed(position, k.yaw, k.pitch);
            let view = SavedView { name: k.name, camera, time: k.time, tuning, sampling: k.sampling, pcf: k.pcf };
            finite.then_some((lab, view))
        })
        .collect())
}
