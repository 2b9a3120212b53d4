//! Flat textures.

/// A black-and-white checkerboard of `squares` x `squares` squares: the texture-filtering
/// scene's floor, whose far field should average to 0.5 grey.
pub fn checkerboard(size: u32, squares: u32) -> image::RgbImage {
    let cell = size / squares;
    image::RgbImage::from_fn(size, size, |x, y| {
        let white = (x / cell + y / cell).is_multiple_of(2);
        image::Rgb([if white { 255 } else { 0 }; 3])
    })
}
