//! egui's textures of pictures that came back to the CPU: the difference view's heat map in
//! both apps (FLIP runs on the CPU), and natively both pictures, which its render worker draws
//! on a device of its own (the page hands egui the renderers' own textures instead).

use crate::Textures;
use egui::{Color32, ColorImage, TextureHandle, TextureOptions};
use image::RgbaImage;
use shadelab_render::Pictures;
use shadelab_workbench::Heat;

fn colour_image(image: &RgbaImage) -> ColorImage {
    ColorImage::from_rgba_unmultiplied([image.width() as usize, image.height() as usize], image.as_raw())
}

/// The difference view's heat map on screen, what it measures, and the frame it is of.
pub struct HeatMap {
    texture: TextureHandle,
    pub heat: Heat,
    pub frame: u64,
}

impl HeatMap {
    /// Shows `heat_map` (of `frame`, measuring `heat`) in place of the one before, if any.
    pub fn show(shown: &mut Option<HeatMap>, ctx: &egui::Context, heat_map: &RgbaImage, heat: Heat, frame: u64) {
        let image = colour_image(heat_map);
        match shown {
            Some(shown) => {
                shown.texture.set(image, TextureOptions::LINEAR);
                (shown.heat, shown.frame) = (heat, frame);
            }
            None => {
                let texture = ctx.load_texture("difference", image, TextureOptions::LINEAR);
                *shown = Some(HeatMap { texture, heat, frame });
            }
        }
    }

    /// The texture and what it measures, as [`Textures::difference`] takes them.
    pub fn texture(&self) -> (egui::TextureId, Heat) {
        (self.texture.id(), self.heat)
    }
}

/// Both pictures of the pair and their heat map, as they come back.
#[derive(Default)]
pub struct ReadBack {
    pictures: Option<[TextureHandle; 2]>,
    heat_map: Option<HeatMap>,
}

impl ReadBack {
    /// Puts `pictures` into the textures: a part of the wipe where it lies in the whole
    /// picture of `size`, which the whole pair replaces once the camera rests; a side not
    /// drawn keeps its picture.
    pub fn show(&mut self, ctx: &egui::Context, pictures: &Pictures, size: [u32; 2]) {
        let textures = self.pictures.get_or_insert_with(|| {
            // Until a picture arrives, it is blank.
            let blank = ColorImage::filled([1, 1], Color32::BLACK);
            ["student", "reference"].map(|name| ctx.load_texture(name, blank.clone(), TextureOptions::LINEAR))
        });
        let columns = pictures.parts.map_or([None; 2], |columns| columns.map(Some));
        let whole = [size[0] as usize, size[1] as usize];
        let sides = [&pictures.student, &pictures.reference];
        for ((texture, picture), column) in textures.iter_mut().zip(sides).zip(columns) {
            let Some(picture) = picture.as_ref().map(colour_image) else { continue };
            match column {
                None => texture.set(picture, TextureOptions::LINEAR),
                Some(column) => {
                    if texture.size() != whole {
                        texture.set(ColorImage::filled(whole, Color32::BLACK), TextureOptions::LINEAR);
                    }
                    if column as usize + picture.size[0] <= whole[0] && picture.size[1] == whole[1] {
                        texture.set_partial([column as usize, 0], picture, TextureOptions::LINEAR);
                    }
                }
            }
        }
    }

    /// Shows the pair's difference, `heat_map` measuring `heat`, of `frame`.
    pub fn show_difference(&mut self, ctx: &egui::Context, heat_map: &RgbaImage, heat: Heat, frame: u64) {
        HeatMap::show(&mut self.heat_map, ctx, heat_map, heat, frame);
    }

    /// The textures for the shared window's pictures.
    pub fn textures(&self) -> Textures {
        let [student, reference] = match &self.pictures {
            Some(pictures) => pictures.each_ref().map(|t| Some(t.id())),
            None => [None, None],
        };
        Textures {
            student,
            reference,
            difference: self.heat_map.as_ref().map(HeatMap::texture),
            paint: crate::pictures::egui_image,
        }
    }
}
