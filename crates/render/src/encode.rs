//! Display values in 8 bits: what a picture for the screen or a PNG file holds.

/// The 8-bit RGBA picture of `Rgba16Float` texels (little-endian, four channels a pixel):
/// the bytes [`crate::FloatImage::to_rgba8`] gives for the same texels taken to f32 first, by
/// a table of every half float's 8-bit value, so a picture for display skips the float one.
pub fn rgba16f_to_rgba8(texels: &[u8], out: &mut Vec<u8>) {
    /// Each half float's 8-bit value; `NAN` where it is a NaN.
    const NAN: u16 = 256;
    static UNORM8: std::sync::LazyLock<Vec<u16>> = std::sync::LazyLock::new(|| {
        (0..=u16::MAX)
            .map(|bits| {
                let c = half::f16::from_bits(bits).to_f32();
                if c.is_nan() { NAN } else { u16::from(unorm8(c)) }
            })
            .collect()
    });
    let table = &*UNORM8;
    for texel in texels.chunks_exact(8) {
        let channel = |i: usize| table[usize::from(u16::from_le_bytes([texel[2 * i], texel[2 * i + 1]]))];
        let values = [channel(0), channel(1), channel(2), channel(3)];
        if values.contains(&NAN) {
            out.extend_from_slice(&[255, 0, 255, 255]);
        } else {
            out.extend(values.map(|v| v as u8));
        }
    }
}

/// `c` clamped to [0, 1] as an 8-bit value, rounded half away from zero: `(c * 255).round()`
/// without a call into the C library's `roundf` (x86-64 has no rounding instruction in its
/// baseline), which was the costliest step of turning a grader's render into a picture.
pub(crate) fn unorm8(c: f32) -> u8 {
    let x = c.clamp(0.0, 1.0) * 255.0;
    let whole = x as u8;
    // `x - whole` is exact: `whole` is `x` truncated, and for x >= 1 the two are within a
    // factor of two of each other (Sterbenz), so a midpoint is seen as one.
    whole + u8::from(x - f32::from(whole) >= 0.5)
}

#[cfg(test)]
mod tests {
    use super::{rgba16f_to_rgba8, unorm8};
    use crate::FloatImage;

    #[test]
    fn half_floats_turn_into_the_bytes_their_f32_values_do() {
        // Every half float in every channel, NaNs among them, against the float picture's path.
        let halves: Vec<u16> = (0..=u16::MAX).flat_map(|h| [h, 0x3c00, h.rotate_left(5), h]).collect();
        let texels: Vec<u8> = halves.iter().flat_map(|h| h.to_le_bytes()).collect();
        let pixels: Vec<[f32; 4]> =
            halves.chunks_exact(4).map(|p| std::array::from_fn(|i| half::f16::from_bits(p[i]).to_f32())).collect();
        let float = FloatImage { width: 256, height: 256, pixels };
        let mut bytes = Vec::new();
        rgba16f_to_rgba8(&texels, &mut bytes);
        assert_eq!(bytes, float.to_rgba8().into_raw());
    }

    fn rounded(c: f32) -> u8 {
        (c.clamp(0.0, 1.0) * 255.0).round() as u8
    }

    #[test]
    fn eight_bit_values_round_as_f32_round_does() {
        // Every float near each rounding midpoint k + 1/2 (the values where a shortcut such
        // as `+ 0.5` then truncation goes wrong), and a spread of the others.
        for k in 0..255u32 {
            let mid = (k as f32 + 0.5) / 255.0;
            let mut c = f32::from_bits(mid.to_bits() - 64);
            for _ in 0..128 {
                assert_eq!(unorm8(c), rounded(c), "{c:e} (bits {:#x})", c.to_bits());
                c = f32::from_bits(c.to_bits() + 1);
            }
        }
        let ends = (-1.0f32).to_bits();
        for bits in (0..1.5f32.to_bits()).step_by(9973).chain((0x8000_0000..ends).step_by(99991)) {
            let c = f32::from_bits(bits);
            assert_eq!(unorm8(c), rounded(c), "{c:e}");
        }
        for c in [f32::INFINITY, f32::NEG_INFINITY, 0.0, -0.0, 1.0, 2.0] {
            assert_eq!(unorm8(c), rounded(c), "{c:e}");
        }
    }
}
