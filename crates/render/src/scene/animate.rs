//! The scene evaluated at one instant: every matrix the frame needs, in f64.
//!
//! Rendering is a pure function of (scene, time, viewport): the same inputs give the same
//! matrices, so renders at a given `t` are reproducible.

use super::{Camera, Material, Scene};
use crate::math::{self, NonFiniteMatrix};
use glam::{DMat4, DVec3};

/// One object's placement at the instant, plus what the passes need to draw it.
#[derive(Clone, Debug)]
pub struct ObjectState {
    /// Mesh file name under `assets/meshes/`.
    pub mesh: String,
    pub model: DMat4,
    pub model_view: DMat4,
    pub normal_matrix: DMat4,
    pub material: Material,
    pub casts_shadow: bool,
    pub receives_shadow: bool,
    pub reflective: bool,
}

#[derive(Clone, Debug)]
pub struct LightState {
    pub position: DVec3,
    pub target: DVec3,
    pub up: DVec3,
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    /// The light camera's projection (square, [0, 1] depth), present when it casts shadows.
    pub projection: DMat4,
}

#[derive(Clone, Debug)]
pub struct FrameState {
    pub time: f64,
    pub view: DMat4,
    pub inv_view: DMat4,
    pub projection: DMat4,
    pub light: Option<LightState>,
    pub objects: Vec<ObjectState>,
}

impl FrameState {
    /// Evaluates `scene` at `time` seconds for a viewport of the given aspect ratio. Fails when
    /// a matrix would not be finite (a camera whose eye equals its target, say).
    pub fn at(scene: &Scene, time: f64, aspect: f64) -> Result<Self, NonFiniteMatrix> {
        Self::with_camera(scene, &scene.camera, time, aspect)
    }

    /// [`FrameState::at`] seen through another camera (a grading view, the workbench's
    /// free camera).
    pub fn with_camera(scene: &Scene, camera: &Camera, time: f64, aspect: f64) -> Result<Self, NonFiniteMatrix> {
        let c = camera;
        let view = math::look_at(c.position.into(), c.target.into(), c.up.into())
            .ok_or(NonFiniteMatrix("camera view (position equals target)"))?;
        let inv_view = math::rigid_inverse(view);
        let projection = math::perspective(c.fovy_deg, aspect.max(f64::MIN_POSITIVE), c.near, c.far);

        let light = scene.light.as_ref().map(|l| {
            let orbit = DMat4::from_rotation_y((l.orbit_deg_per_s * time).to_radians());
            let projection =
                l.shadow.as_ref().map_or(DMat4::IDENTITY, |s| math::perspective(s.fovy_deg, 1.0, s.near, s.far));
            LightState {
                position: orbit.transform_point3(l.position.into()),
                target: l.target.into(),
                up: l.up.into(),
                ambient: l.ambient.into(),
                diffuse: l.diffuse.into(),
                specular: l.specular.into(),
                projection,
            }
        });

        let place = |mesh: &str, model: DMat4, material: &Material, flags: [bool; 3]| {
            let [casts_shadow, receives_shadow, reflective] = flags;
            ObjectState {
                mesh: mesh.to_owned(),
                model,
                model_view: view * model,
                normal_matrix: math::normal_matrix(view * model),
                material: material.clone(),
                casts_shadow,
                receives_shadow,
                reflective,
            }
        };
        let mut objects: Vec<ObjectState> = scene
            .objects
            .iter()
            .map(|o| {
                let t = &o.transform;
                let model = DMat4::from_translation(t.translation.into())
                    * DMat4::from_rotation_y((t.rotation_y_deg + o.spin_deg_per_s * time).to_radians())
                    * DMat4::from_scale(t.scale.into());
                place(&o.mesh, model, &o.material, [o.casts_shadow, o.receives_shadow, o.reflective])
            })
            .collect();
        if let (Some(l), Some(marker)) = (&light, scene.light.as_ref().and_then(|l| l.marker.as_ref())) {
            let model = DMat4::from_translation(l.position) * DMat4::from_scale(DVec3::splat(marker.radius));
            objects.push(place(&marker.mesh, model, &Material::emissive([1.0; 3]), [false; 3]));
        }

        let state = Self { time, view, inv_view, projection, light, objects };
        state.check_finite()?;
        Ok(state)
    }

    fn check_finite(&self) -> Result<(), NonFiniteMatrix> {
        let mut matrices = vec![
            ("camera view", self.view),
            ("inverse camera view", self.inv_view),
            ("camera projection", self.projection),
        ];
        if let Some(l) = &self.light {
            matrices.push(("light projection", l.projection));
            matrices.push(("light position", DMat4::from_translation(l.position)));
        }
        for o in &self.objects {
            matrices.extend([("model", o.model), ("model-view", o.model_view), ("normal", o.normal_matrix)]);
        }
        match matrices.into_iter().find(|(_, m)| !m.is_finite()) {
            Some((what, _)) => Err(NonFiniteMatrix(what)),
            None => Ok(()),
        }
    }
}
