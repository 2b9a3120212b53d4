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

/// A tangent-space normal map of `cells` x `cells` round bumps on a flat ground: the normal-
/// mapping lab's surface. Each bump is a spherical cap, so its normals lean every way around
/// it, and a tangent frame that is mirrored, swapped or rotated shows as light from the wrong
/// side. Encoded as colours `n * 0.5 + 0.5`, with x along +u (right in the image), y along +v
/// (down the image, the way texture rows run) and z out of the surface.
pub fn bump_normal_map(size: u32, cells: u32) -> image::RgbImage {
    let cell = size as f64 / cells as f64;
    // Bumps fill 80% of a cell's width and rise to 60% of their radius.
    let radius = 0.4 * cell;
    let sphere = radius / 0.8;
    image::RgbImage::from_fn(size, size, |x, y| {
        let local = |p: u32| (p as f64 + 0.5) % cell - 0.5 * cell;
        let (dx, dy) = (local(x), local(y));
        let n = if dx * dx + dy * dy < radius * radius {
            // The cap of a sphere of radius `sphere` centred below the surface.
            let z = (sphere * sphere - dx * dx - dy * dy).sqrt();
            [dx / sphere, dy / sphere, z / sphere]
        } else {
            [0.0, 0.0, 1.0]
        };
        image::Rgb(n.map(|c| ((c * 0.5 + 0.5) * 255.0).round() as u8))
    })
}
