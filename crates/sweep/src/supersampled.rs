//! The truth of a textured picture: the same picture at 16 samples a pixel, the texture at its
//! full size with trilinear filtering, box-filtered down. What the cube-map sweep and the
//! workbench's "How wrong" of a lab with a texture measure against.

use crate::luminance;
use shadelab_render::scene::Sampling;
use shadelab_render::{FloatImage, Msaa, Parameter, RenderRequest, Renderer, View};

/// The truth's samples per pixel along each axis.
pub const SUPERSAMPLE: u32 = 4;

/// The request of `request`'s truth, by the reference's code: [`SUPERSAMPLE`]² samples a pixel,
/// the scene's texture at its own size with trilinear filtering, whatever size and filtering
/// `request` chose; multisampling off and the whole final image. [`truth`] reads it as the
/// picture's luminance.
pub fn truth_request(request: &RenderRequest) -> RenderRequest {
    let mut tuning = request.tuning.clone();
    tuning.unset(Parameter::TextureSize);
    tuning.unset(Parameter::Anisotropy);
    RenderRequest {
        width: request.width * SUPERSAMPLE,
        height: request.height * SUPERSAMPLE,
        msaa: Msaa::Off,
        view: View::Final,
        sampling: Some(Sampling { mipmaps: true, anisotropy: 1 }),
        mip_debug: false,
        crop: None,
        read_depth: false,
        read_shadow_map: false,
        tuning,
        ..request.clone()
    }
}

/// The luminance of the picture a request asks for as it truly is: `big`, the picture of its
/// [`truth_request`], box-filtered down. Row by row, the request's width by its height.
pub fn truth_of(big: &FloatImage) -> Vec<f64> {
    crate::box_filtered_luminance(big, SUPERSAMPLE)
}

/// The luminance of the picture `request` asks for as it truly is, drawn by `reference` (see
/// [`truth_request`]).
pub fn truth(reference: &mut Renderer, request: &RenderRequest) -> Result<Vec<f64>, String> {
    let big = reference.render(&truth_request(request)).map_err(|e| e.to_string())?.image;
    Ok(truth_of(&big))
}

/// The root of the mean squared difference of `image`'s luminance from `truth` ([`truth`] of
/// the same request), over the whole picture.
pub fn luminance_rmse(image: &FloatImage, truth: &[f64]) -> f64 {
    let squared: f64 = image.pixels.iter().zip(truth).map(|(p, t)| (luminance(*p) - t).powi(2)).sum();
    (squared / truth.len().max(1) as f64).sqrt()
}
