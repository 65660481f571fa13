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

/// A buffer of `count` copies of `value` (`None`: a count that overflowed), or
/// [`Error::Invalid`] naming `what`, the `size` asked for and the memory it would take where the
/// allocator refuses it — so a film or grid too large for the machine (`-D res=65536`,
/// `--resolution 1000000`) is an error, not an abort.
pub fn try_filled<T: Clone>(
    what: &str,
    size: &str,
    count: Option<usize>,
    value: T,
) -> Result<Vec<T>> {
    let bytes = count.and_then(|n| n.checked_mul(std::mem::size_of::<T>()));
    let mut v = Vec::new();
    match (count, bytes) {
        (Some(n), Some(_)) if v.try_reserve_exact(n).is_ok() => {
            v.resize(n, value);
            Ok(v)
        }
        _ => Err(Error::invalid(
            what,
            format!(
                "{size} would need {} of memory, more than can be allocated",
                bytes.map_or_else(
                    || "more bytes than the address space".to_string(),
                    human_bytes
                )
            ),
        )),
    }
}

/// `bytes` as "12.3 GB" (decimal units).
fn human_bytes(bytes: usize) -> String {
    let b = bytes as f64;
    match b {
        b if b >= 1e15 => format!("{:.1} PB", b / 1e15),
        b if b >= 1e12 => format!("{:.1} TB", b / 1e12),
        b if b >= 1e9 => format!("{:.1} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        _ => format!("{bytes} bytes"),
    }
}
