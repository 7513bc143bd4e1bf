//! Reading user-named files within a size bound, and the bound on a command's text.
//!
//! Every file a user names (a scene, a checkpoint's configuration, and in the console a script or a
//! session log) is read through [`read_bytes`] or [`read_text`]: only regular files are opened
//! (so `/dev/zero` or a pipe is refused at once instead of being read forever or blocking) and at
//! most the caller's limit of bytes is read, with `Read::take`, so a file that grows while it is
//! read cannot exhaust memory either. The limits on what a scene may hold are in
//! [`crate::scene`]; the README's "Input limits" section lists every limit of the workspace.

use std::fs::File;
use std::io::Read;
use std::path::Path;

/// The longest command (characters) the console passes to the reshaper: far more than a spoken or
/// typed correction needs; the text encoder reads only its first 256 tokens anyway.
pub const MAX_COMMAND_CHARS: usize = 1_000;

/// Why a file was not read. The messages name no path: the caller's error does.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FileError {
    /// The operating system refused (the file does not exist, no permission, ...).
    #[error("{reason}")]
    Io {
        /// The operating system's reason.
        reason: String,
    },
    /// A directory, device, pipe or socket.
    #[error("it is {kind}, not a regular file")]
    NotAFile {
        /// What it is ("a character device").
        kind: &'static str,
    },
    /// More bytes than the caller's limit.
    #[error("it is {size} bytes long; files over {max} bytes are refused")]
    TooLarge {
        /// Its size in bytes (at least `max + 1` when it grew while being read).
        size: u64,
        /// The limit.
        max: u64,
    },
    /// Bytes that are not UTF-8 text.
    #[error("it is not UTF-8 text (the first invalid byte is at offset {offset})")]
    NotUtf8 {
        /// Byte offset of the first invalid sequence.
        offset: usize,
    },
}

/// A command over [`MAX_COMMAND_CHARS`] characters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the command is {chars} characters long; commands over {max} characters are refused")]
pub struct CommandTooLong {
    /// The command's length in characters.
    pub chars: usize,
    /// The limit, [`MAX_COMMAND_CHARS`].
    pub max: usize,
}

/// Refuses a command longer than [`MAX_COMMAND_CHARS`] characters.
pub fn check_command(text: &str) -> Result<(), CommandTooLong> {
    let chars = text.chars().count();
    if chars > MAX_COMMAND_CHARS { Err(CommandTooLong { chars, max: MAX_COMMAND_CHARS }) } else { Ok(()) }
}

/// `value` for an error message: as written, but in scientific notation when it is huge (`1e308`,
/// not 309 digits). By reference, as error formats pass fields.
pub fn readable_number(value: &f64) -> String {
    if value.abs() < 1e6 { value.to_string() } else { format!("{value:e}") }
}

/// The bytes of the regular file at `path`, refusing anything else and any file over `max_bytes`.
pub fn read_bytes(path: &Path, max_bytes: u64) -> Result<Vec<u8>, FileError> {
    // The kind is checked before opening: opening a FIFO blocks until someone writes to it.
    check_regular(&std::fs::metadata(path).map_err(io)?, max_bytes)?;
    let file = File::open(path).map_err(io)?;
    let metadata = file.metadata().map_err(io)?;
    check_regular(&metadata, max_bytes)?;
    let mut bytes = Vec::with_capacity(usize::try_from(metadata.len()).unwrap_or(0));
    file.take(max_bytes.saturating_add(1)).read_to_end(&mut bytes).map_err(io)?;
    let size = bytes.len() as u64;
    if size > max_bytes { Err(FileError::TooLarge { size, max: max_bytes }) } else { Ok(bytes) }
}

/// The text of the regular file at `path`, refusing anything else, any file over `max_bytes`
/// and bytes that are not UTF-8.
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, FileError> {
    String::from_utf8(read_bytes(path, max_bytes)?)
        .map_err(|error| FileError::NotUtf8 { offset: error.utf8_error().valid_up_to() })
}

fn check_regular(metadata: &std::fs::Metadata, max_bytes: u64) -> Result<(), FileError> {
    if !metadata.is_file() {
        return Err(FileError::NotAFile { kind: kind_of(&metadata.file_type()) });
    }
    if metadata.len() > max_bytes {
        return Err(FileError::TooLarge { size: metadata.len(), max: max_bytes });
    }
    Ok(())
}

fn io(error: std::io::Error) -> FileError {
    FileError::Io { reason: error.to_string() }
}

#[cfg(unix)]
fn kind_of(file_type: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if file_type.is_dir() {
        "a directory"
    } else if file_type.is_char_device() {
        "a character device"
    } else if file_type.is_block_device() {
        "a block device"
    } else if file_type.is_fifo() {
        "a pipe"
    } else if file_type.is_socket() {
        "a socket"
    } else {
        "something other than a file"
    }
}

#[cfg(not(unix))]
fn kind_of(file_type: &std::fs::FileType) -> &'static str {
    if file_type.is_dir() { "a directory" } else { "something other than a file" }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_device_is_refused_without_reading_it() {
        let error = read_bytes(Path::new("/dev/zero"), 1024).unwrap_err();
        assert_eq!(error, FileError::NotAFile { kind: "a character device" });
        assert_eq!(error.to_string(), "it is a character device, not a regular file");
    }

    #[test]
    fn a_directory_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(read_bytes(dir.path(), 1024).unwrap_err(), FileError::NotAFile { kind: "a directory" });
    }

    #[test]
    fn a_file_over_the_limit_is_refused_with_its_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.toml");
        std::fs::write(&path, vec![b'a'; 11]).unwrap();
        assert_eq!(read_bytes(&path, 10).unwrap_err(), FileError::TooLarge { size: 11, max: 10 });
        assert_eq!(read_text(&path, 11).unwrap(), "a".repeat(11));
    }

    #[test]
    fn invalid_utf8_names_the_offset() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, b"ab\xffc").unwrap();
        assert_eq!(read_text(&path, 10).unwrap_err(), FileError::NotUtf8 { offset: 2 });
    }

    #[test]
    fn a_missing_file_gives_the_operating_systems_reason() {
        let error = read_text(Path::new("/no/such/scene.toml"), 10).unwrap_err();
        assert!(error.to_string().contains("No such file"), "{error}");
    }

    #[test]
    fn huge_numbers_read_in_scientific_notation() {
        assert_eq!(readable_number(&1e308), "1e308");
        assert_eq!(readable_number(&-0.25), "-0.25");
        assert_eq!(readable_number(&f64::NAN), "NaN");
    }

    #[test]
    fn a_command_over_the_limit_is_refused_counting_characters() {
        assert!(check_command(&"é".repeat(MAX_COMMAND_CHARS)).is_ok());
        let error = check_command(&"a".repeat(MAX_COMMAND_CHARS + 1)).unwrap_err();
        assert_eq!(error.to_string(), "the command is 1001 characters long; commands over 1000 characters are refused");
    }
}
