//! What a frame writes into the uniform structs: the camera, light and objects of the scene's
//! state at the frame's time, as f32 for the GPU (a matrix that does not fit is an error, not
//! an infinity drawn).

use super::uniforms::{CameraUniform, LightUniform, MaterialUniform, ObjectUniform, ShadowParamsUniform};
use crate::math::{NonFiniteMatrix, to_gpu};
use crate::scene::{FrameState, ObjectState, Shadow};
use bytemuck::Zeroable;
use glam::DVec3;

fn vec3(v: DVec3) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, 0.0]
}

fn rgb(c: [f64; 3]) -> [f32; 4] {
    vec3(c.into())
}

impl CameraUniform {
    pub fn new(state: &FrameState) -> Result<Self, NonFiniteMatrix> {
        Ok(Self {
            view: to_gpu(state.view, "camera view")?,
            projection: to_gpu(state.projection, "camera projection")?,
            inv_view: to_gpu(state.inv_view, "inverse camera view")?,
        })
    }
}

impl LightUniform {
    /// The light of the frame; a scene without a light gets a black one.
    pub fn new(state: &FrameState) -> Result<Self, NonFiniteMatrix> {
        let Some(l) = &state.light else {
            return Ok(Self::zeroed());
        };
        Ok(Self {
            position: vec3(l.position),
            look_at: vec3(l.target),
            up: vec3(l.up),
            ambient: vec3(l.ambient),
            diffuse: vec3(l.diffuse),
            specular: vec3(l.specular),
            projection: to_gpu(l.projection, "light projection")?,
        })
    }
}

impl ShadowParamsUniform {
    pub fn new(shadow: Option<&Shadow>, pcf: bool) -> Self {
        Self { bias: shadow.map_or(0.0, |s| s.bias as f32), pcf_enabled: pcf as u32, _pad: [0; 2] }
    }
}

impl ObjectUniform {
    pub fn new(object: &ObjectState) -> Result<Self, NonFiniteMatrix> {
        let m = &object.material;
        Ok(Self {
            model: to_gpu(object.model, "model")?,
            model_view: to_gpu(object.model_view, "model-view")?,
            normal_matrix: to_gpu(object.normal_matrix, "normal")?,
            material: MaterialUniform {
                ambient: rgb(m.ambient),
                diffuse: rgb(m.diffuse),
                specular: rgb(m.specular),
                emission: [m.emission[0] as f32, m.emission[1] as f32, m.emission[2] as f32],
                shininess: m.shininess as f32,
            },
            receives_shadow: object.receives_shadow as u32,
            reflective: object.reflective as u32,
            _pad: [0; 2],
        })
    }
}
