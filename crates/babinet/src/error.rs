//! Errors with provenance: every user-facing error names the file, the line and the element.

use std::fmt;
use std::path::PathBuf;

/// Where in an input file something went wrong. `line`/`column` are 1-based; 0 means unknown.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    pub file: PathBuf,
    pub line: u32,
    pub column: u32,
    /// The element (XML tag with its `name`/`type`, PLY header line, OBJ statement…).
    pub element: String,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
            if self.column > 0 {
                write!(f, ":{}", self.column)?;
            }
        }
        if !self.element.is_empty() {
            write!(f, " in {}", self.element)?;
        }
        Ok(())
    }
}

/// The error type of the babinet library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Malformed or unsupported input in a scene, mesh or spectrum file.
    #[error("{location}: {message}")]
    Parse { location: Location, message: String },
    /// A file that could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A value outside its physical or documented range (negative wavelength, NaN vertex…).
    #[error("invalid {what}: {message}")]
    Invalid { what: String, message: String },
}

impl Error {
    pub fn parse(location: Location, message: impl Into<String>) -> Self {
        Error::Parse {
            location,
            message: message.into(),
        }
    }
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
    pub fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            what: what.into(),
            message: message.into(),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
