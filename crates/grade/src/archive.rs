//! A submission as one zip laid out like `shaders/` (`<lab>/<file>`): what the page offers
//! as its download, and how files given back to it (that zip, another, or single files) are
//! placed into labs. Each file is decoded as the native workbench and the grader decode a saved
//! file, and refused above [`MAX_FILE_BYTES`] as the grader refuses it.

use crate::submission::MAX_FILE_BYTES;
use crate::zip::{self, Zip};
use shadelab_render::Lab;
use shadelab_render::shader::SourceFile;
use std::path::Path;

/// The submission zip of `files`: `(lab, file name, text)`, each as `<lab>/<file>`.
pub fn pack(files: &[(Lab, String, String)]) -> Vec<u8> {
    let mut zip = Zip::default();
    for (lab, name, text) in files {
        zip.add(&format!("{}/{name}", lab.name()), text.as_bytes(), false);
    }
    zip.finish()
}

/// An uploaded file's lab files: a zip's entries, or the file itself, each placed by its name
/// (`shadow/light.wgsl`, `shaders/shadow/light.wgsl` or just `light.wgsl`) and decoded as the
/// native workbench decodes a saved file. Names no lab has are listed as skipped.
pub fn unpack(name: &str, bytes: &[u8]) -> Result<Unpacked, String> {
    let entries = if name.to_ascii_lowercase().ends_with(".zip") {
        zip::read(bytes).map_err(|e| format!("{name}: {e}"))?
    } else {
        vec![(name.to_owned(), bytes.to_vec())]
    };
    let mut unpacked = Unpacked::default();
    for (path, bytes) in entries {
        let path = path.replace('\\', "/");
        let mut parts = path.rsplit('/');
        let file = parts.next().unwrap_or_default().to_owned();
        let folder = parts.next();
        let lab = Lab::ALL
            .iter()
            .copied()
            .filter(|lab| lab.files().contains(&file.as_str()))
            .find(|lab| folder.is_none_or(|f| f == lab.name() || Lab::ALL.iter().all(|l| l.name() != f)));
        let Some(lab) = lab else {
            unpacked.skipped.push(path);
            continue;
        };
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(format!("{path}: {} bytes, more than a lab file may have ({MAX_FILE_BYTES})", bytes.len()));
        }
        let shown = Path::new("shaders").join(lab.name()).join(&file);
        match SourceFile::from_bytes(&shown, bytes) {
            Ok(source) => unpacked.files.push((lab, file, source.text.clone())),
            Err(d) => return Err(d.to_string()),
        }
    }
    Ok(unpacked)
}

#[derive(Debug, Default)]
pub struct Unpacked {
    pub files: Vec<(Lab, String, String)>,
    pub skipped: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_downloaded_submission_uploads_back_and_strays_are_named() {
        let [shadow, envmap] = ["shadow", "envmap"].map(|name| Lab::from_name(name).unwrap());
        let files = vec![
            (shadow, "light.wgsl".to_owned(), "fn a() {}\n".to_owned()),
            (envmap, "envmap.wgsl".to_owned(), "fn b() {}\n".to_owned()),
        ];
        let zip = pack(&files);
        assert_eq!(unpack("submission.zip", &zip).unwrap().files, files);
        // A file on its own, saved by Notepad as UTF-16, is placed by its name.
        let utf16: Vec<u8> =
            [0xff, 0xfe].into_iter().chain("fn c() {}".encode_utf16().flat_map(u16::to_le_bytes)).collect();
        let one = unpack("shadow.wgsl", &utf16).unwrap();
        assert_eq!(one.files, vec![(shadow, "shadow.wgsl".to_owned(), "fn c() {}".to_owned())]);
        let stray = unpack("notes.txt", b"hello").unwrap();
        assert!(stray.files.is_empty() && stray.skipped == ["notes.txt"]);
        assert!(unpack("broken.zip", b"PK no").is_err());
        let large = vec![b' '; MAX_FILE_BYTES as usize + 1];
        assert!(unpack("light.wgsl", &large).unwrap_err().contains("more than a lab file may have"));
    }
}
