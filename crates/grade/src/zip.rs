//! Zip archives: what Gradescope's upload takes and what the browser workbench downloads as a
//! submission, each entry deflated where that makes it smaller (miniz_oxide) and stored
//! otherwise.

/// A zip archive being written.
#[derive(Default)]
pub struct Zip {
    data: Vec<u8>,
    central: Vec<u8>,
    entries: u16,
}

impl Zip {
    pub fn add(&mut self, name: &str, bytes: &[u8], executable: bool) {
        let crc = crc32(bytes);
        let offset = self.data.len() as u32;
        let deflated = miniz_oxide::deflate::compress_to_vec(bytes, 6);
        let (method, data) = if deflated.len() < bytes.len() { (8u16, &deflated[..]) } else { (0, bytes) };
        let (size, packed, name_len) = (bytes.len() as u32, data.len() as u32, name.len() as u16);
        // Local file header: version 2.0, no flags, the method, no time.
        for field in [&0x0403_4b50u32.to_le_bytes()[..], &20u16.to_le_bytes(), &[0; 2], &method.to_le_bytes(), &[0; 4]]
        {
            self.data.extend_from_slice(field);
        }
        for field in [crc, packed, size] {
            self.data.extend_from_slice(&field.to_le_bytes());
        }
        self.data.extend_from_slice(&name_len.to_le_bytes());
        self.data.extend_from_slice(&[0; 2]);
        self.data.extend_from_slice(name.as_bytes());
        self.data.extend_from_slice(data);
        // Central directory entry, made by Unix (3) so the mode in the external attributes counts.
        let mode: u32 = if executable { 0o100755 } else { 0o100644 };
        self.central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        self.central.extend_from_slice(&(0x0300u16 | 20).to_le_bytes());
        for field in [20u16, 0, method, 0, 0] {
            self.central.extend_from_slice(&field.to_le_bytes());
        }
        for field in [crc, packed, size] {
            self.central.extend_from_slice(&field.to_le_bytes());
        }
        for field in [name_len, 0, 0, 0, 0] {
            self.central.extend_from_slice(&field.to_le_bytes());
        }
        self.central.extend_from_slice(&(mode << 16).to_le_bytes());
        self.central.extend_from_slice(&offset.to_le_bytes());
        self.central.extend_from_slice(name.as_bytes());
        self.entries += 1;
    }

    pub fn finish(mut self) -> Vec<u8> {
        let (offset, size) = (self.data.len() as u32, self.central.len() as u32);
        self.data.append(&mut self.central);
        self.data.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
        for field in [0u16, 0, self.entries, self.entries] {
            self.data.extend_from_slice(&field.to_le_bytes());
        }
        self.data.extend_from_slice(&size.to_le_bytes());
        self.data.extend_from_slice(&offset.to_le_bytes());
        self.data.extend_from_slice(&[0; 2]);
        self.data
    }
}

/// CRC-32 (IEEE), as zip wants it.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// Why an archive could not be read.
#[derive(Debug, PartialEq, Eq, thiserror::Error)]
pub enum ZipError {
    #[error("not a zip archive, or a damaged one")]
    Damaged,
    #[error("{0}: compressed with a method other than deflate")]
    Method(String),
    #[error("more than {MAX_ENTRIES} files or {} MB unpacked", MAX_UNPACKED >> 20)]
    TooLarge,
}

/// The most files and bytes an archive may unpack to: a submission is a few small text files,
/// and an upload is not trusted.
pub const MAX_ENTRIES: usize = 256;
pub const MAX_UNPACKED: usize = 16 << 20;

/// The files of the archive `bytes`, by their names in it (folders skipped): stored or
/// deflated entries, as every common zip tool writes them, read through the central
/// directory (so entries whose sizes follow their data are read too).
pub fn read(bytes: &[u8]) -> Result<Vec<(String, Vec<u8>)>, ZipError> {
    let u16_at =
        |i: usize| bytes.get(i..i + 2).map(|b| u16::from_le_bytes([b[0], b[1]]) as usize).ok_or(ZipError::Damaged);
    let u32_at = |i: usize| {
        bytes.get(i..i + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize).ok_or(ZipError::Damaged)
    };
    // The end of central directory record: the last signature within its 64 KiB comment's reach.
    let floor = bytes.len().saturating_sub(22 + 0xffff);
    let end = (floor..=bytes.len().saturating_sub(22))
        .rev()
        .find(|&i| bytes[i..i + 4] == 0x0605_4b50u32.to_le_bytes())
        .ok_or(ZipError::Damaged)?;
    let entries = u16_at(end + 10)?;
    if entries > MAX_ENTRIES {
        return Err(ZipError::TooLarge);
    }
    let mut at = u32_at(end + 16)?;
    let mut files = Vec::new();
    let mut unpacked = 0;
    for _ in 0..entries {
        if u32_at(at)? != 0x0201_4b50 {
            return Err(ZipError::Damaged);
        }
        let (method, crc, packed, size) = (u16_at(at + 10)?, u32_at(at + 16)?, u32_at(at + 20)?, u32_at(at + 24)?);
        let (name_len, extra_len, comment_len) = (u16_at(at + 28)?, u16_at(at + 30)?, u16_at(at + 32)?);
        let local = u32_at(at + 42)?;
        let name = bytes.get(at + 46..at + 46 + name_len).ok_or(ZipError::Damaged)?;
        let name = String::from_utf8_lossy(name).into_owned();
        at += 46 + name_len + extra_len + comment_len;
        if name.ends_with('/') {
            continue;
        }
        unpacked += size;
        if unpacked > MAX_UNPACKED {
            return Err(ZipError::TooLarge);
        }
        if u32_at(local)? != 0x0403_4b50 {
            return Err(ZipError::Damaged);
        }
        let data = local + 30 + u16_at(local + 26)? + u16_at(local + 28)?;
        let data = bytes.get(data..data + packed).ok_or(ZipError::Damaged)?;
        let contents = match method {
            0 => data.to_vec(),
            8 => miniz_oxide::inflate::decompress_to_vec_with_limit(data, size).map_err(|_| ZipError::Damaged)?,
            _ => return Err(ZipError::Method(name)),
        };
        if contents.len() != size || crc32(&contents) as usize != crc {
            return Err(ZipError::Damaged);
        }
        files.push((name, contents));
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_the_check_string() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn what_is_written_reads_back_and_damage_is_refused() {
        let mut zip = Zip::default();
        zip.add("shaders/shadow/light.wgsl", b"fn a() {}\n", false);
        zip.add("shaders/shadow/shadow.wgsl", b"", false);
        let bytes = zip.finish();
        let files = read(&bytes).unwrap();
        assert_eq!(files[0], ("shaders/shadow/light.wgsl".to_owned(), b"fn a() {}\n".to_vec()));
        assert_eq!(files[1].1, b"");
        assert_eq!(read(&bytes[..bytes.len() - 3]), Err(ZipError::Damaged));
        let mut flipped = bytes.clone();
        flipped[30 + "shaders/shadow/light.wgsl".len() + 1] ^= 1; // a byte of the first file
        assert_eq!(read(&flipped), Err(ZipError::Damaged));
        assert_eq!(read(b"not a zip"), Err(ZipError::Damaged));
    }

    #[test]
    fn text_is_deflated_and_what_deflate_cannot_shrink_is_stored() {
        let text = b"fn light_view_matrix() {}\n".repeat(20);
        let noise: Vec<u8> = (0..64u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8).collect();
        let mut zip = Zip::default();
        zip.add("light.wgsl", &text, false);
        zip.add("noise", &noise, false);
        let bytes = zip.finish();
        // The methods in the local headers: deflate (8) for the text, stored (0) for the noise.
        assert_eq!(u16::from_le_bytes([bytes[8], bytes[9]]), 8);
        assert!(bytes.len() < text.len(), "the text is smaller in the archive");
        let second = bytes.windows(5).position(|w| w == b"noise").unwrap() - 30;
        assert_eq!(u16::from_le_bytes([bytes[second + 8], bytes[second + 9]]), 0);
        assert_eq!(read(&bytes).unwrap(), vec![("light.wgsl".to_owned(), text), ("noise".to_owned(), noise)]);
    }
}
