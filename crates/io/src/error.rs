//! The one error type of every reader and writer: it always names the file and where in it.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a file an error was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// Nowhere in particular (e.g. the file could not be opened).
    None,
    /// A 1-based line number of a text format.
    Line(u64),
    /// A 0-based byte offset of a binary format.
    Byte(u64),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::None => Ok(()),
            Location::Line(l) => write!(f, ":{l}"),
            Location::Byte(b) => write!(f, " at byte {b}"),
        }
    }
}

/// A reader or writer error naming the file, the place in it and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{}{location}: {message}", path.display())]
pub struct IoError {
    /// The file (or a pseudo-name such as `<memory>`).
    pub path: PathBuf,
    /// Line or byte offset.
    pub location: Location,
    /// What is wrong, in words a user understands.
    pub message: String,
    /// The underlying OS error, if any.
    #[source]
    pub source: Option<std::io::Error>,
}

impl IoError {
    /// An error at a 1-based line of a text file.
    pub fn at_line(path: impl AsRef<Path>, line: u64, message: impl Into<String>) -> Self {
        Self::new(path, Location::Line(line), message)
    }

    /// An error at a 0-based byte offset of a binary file.
    pub fn at_byte(path: impl AsRef<Path>, offset: u64, message: impl Into<String>) -> Self {
        Self::new(path, Location::Byte(offset), message)
    }

    /// An error about a file as a whole.
    pub fn whole(path: impl AsRef<Path>, message: impl Into<String>) -> Self {
        Self::new(path, Location::None, message)
    }

    /// An OS-level error (open, read, write) on a file.
    pub fn os(path: impl AsRef<Path>, err: std::io::Error) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            location: Location::None,
            message: err.to_string(),
            source: Some(err),
        }
    }

    fn new(path: impl AsRef<Path>, location: Location, message: impl Into<String>) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            location,
            message: message.into(),
            source: None,
        }
    }
}

/// Result alias for readers and writers.
pub type Result<T, E = IoError> = std::result::Result<T, E>;

/// Opens a file for a streaming reader, naming it in the error.
pub(crate) fn open_file(path: &Path) -> Result<std::fs::File> {
    std::fs::File::open(path).map_err(|e| IoError::os(path, e))
}

/// The length of a seekable stream (it is left positioned at its end).
pub(crate) fn stream_len(src: &mut impl std::io::Seek, path: &Path) -> Result<u64> {
    src.seek(std::io::SeekFrom::End(0))
        .map_err(|e| IoError::os(path, e))
}
