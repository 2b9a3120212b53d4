//! The pictures a compare view shows, made on the CPU from a scene's [`crate::Pair`]: what the
//! native workbench's worker sends its window (a device of its own, so the pictures cross as
//! 8-bit images). While the camera moves only what the view shows is drawn (in the wipe, the
//! part of each picture on screen); the rest of the pair follows once it rests.

use crate::assets::Assets;
use crate::renderers::Pairs;
use crate::{Crop, RenderError, RenderRequest, Scene, Shown};
use std::hash::Hash;
use std::time::Duration;

/// Pictures of one request: those a view shows, or their parts on screen.
#[derive(Clone, Debug, PartialEq)]
pub struct Pictures {
    pub student: Option<image::RgbaImage>,
    pub reference: Option<image::RgbaImage>,
    /// How long the student's picture took to draw.
    pub student_time: Duration,
    /// Set when the pictures are only the parts on screen (a wipe's, see [`Shown::parts`]):
    /// the column of the whole picture at which each begins, the student's and the
    /// reference's.
    pub parts: Option<[u32; 2]>,
}

impl Pictures {
    /// The student's picture when it is whole, not a part.
    pub fn whole_student(&self) -> Option<&image::RgbaImage> {
        self.student.as_ref().filter(|_| self.parts.is_none())
    }

    /// The reference's picture when it is whole, not a part.
    pub fn whole_reference(&self) -> Option<&image::RgbaImage> {
        self.reference.as_ref().filter(|_| self.parts.is_none())
    }

    /// What is left to draw of the whole pair: `None` when both are whole already (parts
    /// are drawn again whole).
    pub fn missing(&self) -> Option<Shown> {
        match (self.whole_student(), self.whole_reference()) {
            (Some(_), Some(_)) => None,
            (None, None) => Some(Shown::Both),
            (None, Some(_)) => Some(Shown::Student),
            (Some(_), None) => Some(Shown::Reference),
        }
    }

    /// These whole pictures completed with `rest`'s.
    pub fn completed(self, rest: Pictures) -> Pictures {
        let whole = self.parts.is_none();
        Pictures {
            student: self.student.filter(|_| whole).or(rest.student),
            reference: self.reference.filter(|_| whole).or(rest.reference),
            student_time: self.student_time.max(rest.student_time),
            parts: None,
        }
    }
}

impl<K: Eq + Hash + Clone, A: Assets> Pairs<K, A> {
    /// The pictures of `request` in the pair of `key` that `shown` names, or their parts on
    /// screen. The student's is a neutral grey of its size while no code of theirs has
    /// compiled, so that the compare views still line up.
    pub fn pictures(
        &mut self,
        key: &K,
        scene: impl Fn() -> Result<Scene, String>,
        request: &RenderRequest,
        shown: Shown,
    ) -> Result<Pictures, String> {
        let split = matches!(shown, Shown::Split { .. });
        let part =
            |crop: Option<Crop>| crop.map(|crop| RenderRequest { crop: split.then_some(crop), ..request.clone() });
        let [student_part, reference_part] = shown.parts(request.width, request.height).map(part);
        let reference = reference_part.as_ref().map(|r| self.reference_picture(key, &scene, r)).transpose()?;
        let (student, student_time) = match &student_part {
            Some(request) => {
                let (picture, time) = self.student_picture(key, &scene, request)?;
                (Some(picture), time)
            }
            None => (None, Duration::ZERO),
        };
        let column = |r: &Option<RenderRequest>| r.as_ref().and_then(|r| r.crop).map_or(0, |c| c.x);
        let parts = split.then(|| [column(&student_part), column(&reference_part)]);
        Ok(Pictures { student, reference, student_time, parts })
    }

    fn reference_picture(
        &mut self,
        key: &K,
        scene: &dyn Fn() -> Result<Scene, String>,
        request: &RenderRequest,
    ) -> Result<image::RgbaImage, String> {
        if let Some((last_key, last_request, picture)) = &self.last_reference
            && last_key == key
            && last_request == request
        {
            return Ok(picture.clone());
        }
        let [_, reference] = self.get(key.clone(), scene)?;
        let (picture, _) = reference.render_rgba8(request).map_err(|e| e.to_string())?;
        self.last_reference = Some((key.clone(), request.clone(), picture.clone()));
        Ok(picture)
    }

    fn student_picture(
        &mut self,
        key: &K,
        scene: &dyn Fn() -> Result<Scene, String>,
        request: &RenderRequest,
    ) -> Result<(image::RgbaImage, Duration), String> {
        let [student, _] = self.get(key.clone(), scene)?;
        match student.render_rgba8(request) {
            Ok(picture) => Ok(picture),
            // The device is gone: the caller makes a new one and asks again.
            Err(e) if self.gpu().lost().is_some() => Err(e.to_string()),
            Err(e) => {
                // Until the student's code first compiles there is nothing of theirs to draw;
                // any other failure is worth a line in the log, since the grey picture hides it.
                if !matches!(e, RenderError::NoShaders) {
                    log::warn!("the student's picture did not render: {e}");
                }
                let grey = image::Rgba([60, 60, 60, 255]);
                let [width, height] = request.target_size();
                Ok((image::RgbaImage::from_pixel(width, height, grey), Duration::ZERO))
            }
        }
    }
}
