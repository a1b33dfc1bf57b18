//! Source texts: reading an input file (the one function every input goes through), and
//! positions in a text for error messages that name a line and column.

use std::io::Read as _;
use std::path::{Path, PathBuf};

/// The largest input file read: far beyond any profile, clip, script or capture we take, and
/// small enough that a wrong file (a disk image, `/dev/zero`) is refused before it is read.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Why an input file was refused; each names the file and what was expected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum InputError {
    #[error("{}: cannot read: {message}", path.display())]
    Open { path: PathBuf, message: String },
    #[error("{}: is {what}, expected a regular file", path.display())]
    NotRegular { path: PathBuf, what: &'static str },
    #[error("{}: is {bytes} bytes, expected a file of at most {} MiB", path.display(), MAX_INPUT_BYTES >> 20)]
    TooLarge { path: PathBuf, bytes: u64 },
    #[error("{}: is not UTF-8 text (byte {offset}), expected a text file", path.display())]
    NotText { path: PathBuf, offset: usize },
}

/// Reads a whole input file as text: a regular file (not a folder, device or pipe, which could
/// hang or never end) of at most [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path) -> Result<String, InputError> {
    let bytes = read_bytes(path)?;
    String::from_utf8(bytes).map_err(|e| InputError::NotText {
        path: path.to_path_buf(),
        offset: e.utf8_error().valid_up_to(),
    })
}

/// Reads a whole input file as bytes (binary formats such as C3D), under the same rules as
/// [`read_text`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, InputError> {
    let open_error = |error: std::io::Error| InputError::Open {
        path: path.to_path_buf(),
        message: io_message(&error),
    };
    // Checked before opening: opening a FIFO for reading blocks until a writer comes.
    check_regular(path, &std::fs::metadata(path).map_err(open_error)?)?;
    let file = std::fs::File::open(path).map_err(open_error)?;
    // And again on what was opened, in case the path changed in between.
    check_regular(path, &file.metadata().map_err(open_error)?)?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(open_error)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge {
            path: path.to_path_buf(),
            bytes: bytes.len() as u64,
        });
    }
    Ok(bytes)
}

fn check_regular(path: &Path, metadata: &std::fs::Metadata) -> Result<(), InputError> {
    let kind = metadata.file_type();
    if kind.is_file() {
        if metadata.len() > MAX_INPUT_BYTES {
            return Err(InputError::TooLarge {
                path: path.to_path_buf(),
                bytes: metadata.len(),
            });
        }
        return Ok(());
    }
    Err(InputError::NotRegular {
        path: path.to_path_buf(),
        what: file_kind(&kind),
    })
}

/// What a file that is not a regular file is, in words.
pub fn file_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_fifo() {
            return "a named pipe";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    if kind.is_dir() {
        "a directory"
    } else if kind.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// An I/O error's words without Rust's " (os error N)" suffix, which says nothing to a user.
pub fn io_message(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.rfind(" (os error ") {
        Some(at) if text.ends_with(')') => text[..at].to_string(),
        _ => text,
    }
}

/// 1-based line and column of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, column)
}

/// Names joined for an "expected one of" message.
pub fn name_list<T>(items: &[T], name: impl Fn(&T) -> &'static str) -> String {
    items.iter().map(name).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_count_from_one() {
        let text = "ab\ncd\nef";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 4), (2, 2));
        assert_eq!(line_column(text, 99), (3, 3));
    }

    #[test]
    fn only_regular_text_files_of_a_sane_size_are_read() {
        let dir = tempfile::tempdir().unwrap();
        let text = dir.path().join("a.toml");
        std::fs::write(&text, "name = \"x\"\n").unwrap();
        assert_eq!(read_text(&text).unwrap(), "name = \"x\"\n");
        let error = read_text(dir.path()).unwrap_err().to_string();
        assert!(
            error.ends_with("is a directory, expected a regular file"),
            "{error}"
        );
        let error = read_text(Path::new("/dev/zero")).unwrap_err().to_string();
        assert_eq!(
            error,
            "/dev/zero: is a character device, expected a regular file"
        );
        let big = dir.path().join("big");
        std::fs::File::create(&big)
            .unwrap()
            .set_len(MAX_INPUT_BYTES + 1)
            .unwrap();
        let error = read_text(&big).unwrap_err().to_string();
        assert!(
            error.contains("expected a file of at most 64 MiB"),
            "{error}"
        );
        let binary = dir.path().join("bin");
        std::fs::write(&binary, b"ab\xff").unwrap();
        let error = read_text(&binary).unwrap_err().to_string();
        assert!(
            error.ends_with("is not UTF-8 text (byte 2), expected a text file"),
            "{error}"
        );
        let error = read_text(&dir.path().join("missing"))
            .unwrap_err()
            .to_string();
        assert!(
            error.ends_with("missing: cannot read: No such file or directory"),
            "{error}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_named_pipe_is_refused_without_waiting_for_a_writer() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("fifo");
        let status = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(status.success());
        let error = read_text(&fifo).unwrap_err().to_string();
        assert!(
            error.ends_with("is a named pipe, expected a regular file"),
            "{error}"
        );
    }
}
