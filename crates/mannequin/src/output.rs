//! Files the program writes: whole or not at all (a temporary file beside the target, then
//! renamed), and never over an existing file unless the caller says it may replace it.

use anyhow::{bail, Context as _};
use std::io::Write as _;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Existing {
    /// An existing file at the path is an error and stays as it was.
    Keep,
    /// An existing file is replaced, atomically.
    Replace,
}

impl Existing {
    /// What an `--overwrite` flag means.
    pub fn replaced_if(overwrite: bool) -> Existing {
        if overwrite {
            Existing::Replace
        } else {
            Existing::Keep
        }
    }
}

/// Checks that `path` can be written, before anything is made: its folder exists and takes
/// new files, and the path is no folder or device, nor an existing file unless `existing` says
/// it may be replaced.
pub fn check_target(path: &Path, existing: Existing) -> anyhow::Result<()> {
    check_free(path, existing)?;
    let folder = folder_of(path);
    if !folder.is_dir() {
        bail!(
            "{}: folder {} does not exist",
            path.display(),
            folder.display()
        );
    }
    tempfile::Builder::new()
        .prefix(".mannequin-check")
        .tempfile_in(folder)
        .map_err(|e| {
            anyhow::anyhow!(
                "{}: cannot write in {}: {}",
                path.display(),
                folder.display(),
                body::source::io_message(&e)
            )
        })?;
    Ok(())
}

/// The name half of [`check_target`]: no folder or device, nor a file to keep.
pub fn check_free(path: &Path, existing: Existing) -> anyhow::Result<()> {
    if let Ok(metadata) = std::fs::metadata(path) {
        if !metadata.is_file() {
            bail!(
                "{}: is {}, expected a file name",
                path.display(),
                body::source::file_kind(&metadata.file_type())
            );
        }
        if existing == Existing::Keep {
            bail!(
                "{} already exists and is kept as it is: choose another name or remove it",
                path.display()
            );
        }
    }
    Ok(())
}

/// The folder a file is made in (`.` for a bare name).
pub fn folder_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

pub fn write_file(path: &Path, bytes: &[u8], existing: Existing) -> anyhow::Result<()> {
    check_target(path, existing)?;
    let failed = || format!("writing {}", path.display());
    let folder = folder_of(path);
    let mut file = tempfile::Builder::new()
        .prefix(".mannequin-")
        .suffix(".tmp")
        .tempfile_in(folder)
        .with_context(failed)?;
    file.write_all(bytes).with_context(failed)?;
    // Temporary files are private (0600); the result gets a normal file's permissions.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(file.path(), std::fs::Permissions::from_mode(0o644))
            .with_context(failed)?;
    }
    let persisted = match existing {
        Existing::Replace => file.persist(path),
        Existing::Keep => file.persist_noclobber(path),
    };
    persisted.map_err(|e| {
        if e.error.kind() == std::io::ErrorKind::AlreadyExists {
            anyhow::anyhow!(
                "{} already exists and is kept as it is: choose another name or remove it",
                path.display()
            )
        } else {
            anyhow::Error::new(e.error).context(failed())
        }
    })?;
    Ok(())
}

/// The files (and folder) one command has written so far: all removed again when it is
/// dropped before [`Written::keep`], so that a failed command leaves nothing behind.
#[derive(Default)]
pub struct Written {
    files: Vec<PathBuf>,
    folder: Option<PathBuf>,
}

impl Written {
    /// Makes the folder the files go into (one level: its own folder must exist).
    pub fn make_folder(&mut self, folder: &Path) -> anyhow::Result<()> {
        std::fs::create_dir(folder)
            .with_context(|| format!("{}: cannot create the folder", folder.display()))?;
        self.folder = Some(folder.to_path_buf());
        Ok(())
    }

    pub fn write(&mut self, path: &Path, bytes: &[u8], existing: Existing) -> anyhow::Result<()> {
        write_file(path, bytes, existing)?;
        self.files.push(path.to_path_buf());
        Ok(())
    }

    /// The command succeeded: what it wrote stays.
    pub fn keep(mut self) {
        self.files.clear();
        self.folder = None;
    }
}

impl Drop for Written {
    fn drop(&mut self) {
        for file in &self.files {
            let _ = std::fs::remove_file(file);
        }
        if let Some(folder) = &self.folder {
            // Only if empty: anything else in it is not ours.
            let _ = std::fs::remove_dir(folder);
        }
    }
}

/// An 8-bit sRGB RGBA picture as PNG bytes.
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut writer = encoder.write_header().context("encoding a PNG")?;
    writer.write_image_data(rgba).context("encoding a PNG")?;
    writer.finish().context("encoding a PNG")?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replace_swaps_the_file_whole_and_keep_refuses() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("stats.json");
        std::fs::write(&path, "old").unwrap();
        let error = write_file(&path, b"new", Existing::Keep)
            .unwrap_err()
            .to_string();
        assert!(error.contains("already exists"), "{error}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        write_file(&path, b"new", Existing::Replace).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        write_file(&dir.path().join("fresh"), b"x", Existing::Keep).unwrap();
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            2,
            "no temporary file left"
        );
        assert!(write_file(&dir.path().join("missing/x.json"), b"x", Existing::Replace).is_err());
    }

    #[test]
    fn a_failed_command_takes_back_what_it_wrote() {
        let dir = tempfile::tempdir().unwrap();
        let folder = dir.path().join("frames");
        let mut written = Written::default();
        written.make_folder(&folder).unwrap();
        written
            .write(&folder.join("a.png"), b"a", Existing::Keep)
            .unwrap();
        written
            .write(&folder.join("b.png"), b"b", Existing::Keep)
            .unwrap();
        drop(written);
        assert!(!folder.exists(), "the folder and its files are gone");
        let mut written = Written::default();
        written
            .write(&dir.path().join("c.png"), b"c", Existing::Keep)
            .unwrap();
        written.keep();
        assert!(dir.path().join("c.png").exists(), "kept after success");
    }

    #[test]
    fn a_folder_or_device_is_no_target_and_says_what_it_is() {
        let dir = tempfile::tempdir().unwrap();
        for existing in [Existing::Keep, Existing::Replace] {
            let error = write_file(dir.path(), b"x", existing)
                .unwrap_err()
                .to_string();
            assert!(
                error.ends_with("is a directory, expected a file name"),
                "{error}"
            );
            let error = check_target(Path::new("/dev/null"), existing)
                .unwrap_err()
                .to_string();
            assert_eq!(
                error,
                "/dev/null: is a character device, expected a file name"
            );
        }
        let error = check_target(&dir.path().join("no/such.png"), Existing::Keep)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("folder") && error.ends_with("does not exist"),
            "{error}"
        );
    }

    #[test]
    fn encoded_pngs_decode_to_the_same_pixels() {
        let rgba: Vec<u8> = (0..4 * 3 * 2).map(|i| i as u8 * 10).collect();
        let bytes = encode_png(3, 2, &rgba).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut out = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut out).unwrap();
        assert_eq!(out, rgba);
    }
}
