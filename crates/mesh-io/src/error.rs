//! The crate's single error type.

use std::fmt;
use std::path::PathBuf;

/// Where in a file a problem was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// 1-based line number of a text file.
    Line(usize),
    /// 0-based byte offset into a binary file (or binary section).
    Byte(u64),
    /// 0-based element number (face, vertex, entry) when neither applies.
    Element(usize),
    /// The whole file (e.g. a count check at the end).
    File,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Byte(b) => write!(f, "byte {b}"),
            Location::Element(e) => write!(f, "element {e}"),
            Location::File => write!(f, "file"),
        }
    }
}

/// Every error `mesh-io` can return. Each variant names the file (the path, or
/// the `name_for_errors` given to a `*_from` reader) and, where it makes sense,
/// the line or byte offset.
///
/// No reader panics on any input: malformed, truncated or hostile files give
/// one of these variants.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshIoError {
    /// The operating system refused to read or write the file.
    #[error("{}: I/O error: {source}", file.display())]
    Io {
        /// File concerned.
        file: PathBuf,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A malformed token, keyword or structure.
    #[error("{}: {at}: {msg}", file.display())]
    Parse {
        /// File concerned.
        file: PathBuf,
        /// Where.
        at: Location,
        /// What was wrong.
        msg: String,
    },
    /// The file ended before all elements announced by the header were read.
    #[error("{}: {at}: unexpected end of file: {msg}", file.display())]
    Truncated {
        /// File concerned.
        file: PathBuf,
        /// Where the data ran out.
        at: Location,
        /// What was being read.
        msg: String,
    },
    /// A header claims more elements than the remaining bytes can possibly
    /// hold. Raised before anything is allocated.
    #[error(
        "{}: {at}: header claims {claimed} {what}, but only {available} bytes remain (at least {min_bytes_each} bytes each)",
        file.display()
    )]
    HostileCount {
        /// File concerned.
        file: PathBuf,
        /// Where the count was declared.
        at: Location,
        /// Element kind (`"vertices"`, `"faces"`, ...).
        what: String,
        /// The claimed count.
        claimed: u64,
        /// Remaining bytes after the header.
        available: u64,
        /// Lower bound on the bytes one element needs.
        min_bytes_each: u64,
    },
    /// A vertex index (face corner or correspondence entry) outside `0..n`.
    #[error("{}: {at}: index {index} (0-based) out of range: only {n} vertices (valid 0-based indices: 0..{n})", file.display())]
    IndexOutOfRange {
        /// File concerned.
        file: PathBuf,
        /// Where.
        at: Location,
        /// The offending index, converted to 0-based.
        index: i64,
        /// Number of valid indices.
        n: usize,
    },
    /// A NaN or infinite coordinate, reported only by strict reads
    /// ([`crate::ReadOptions::strict`]).
    #[error("{}: vertex {vertex}: non-finite coordinate {value}", file.display())]
    NonFinite {
        /// File concerned.
        file: PathBuf,
        /// 0-based vertex index.
        vertex: usize,
        /// The offending value.
        value: f64,
    },
    /// A valid file using a feature this crate does not implement.
    #[error("{}: unsupported: {msg}", file.display())]
    Unsupported {
        /// File concerned.
        file: PathBuf,
        /// Which feature.
        msg: String,
    },
    /// The format could not be determined from the file extension.
    #[error("{}: unknown mesh format (expected extension off/obj/ply/gltf/glb/xyz, any case)", file.display())]
    UnknownFormat {
        /// File concerned.
        file: PathBuf,
    },
    /// A glTF document that the `gltf` crate rejected, or whose accessors,
    /// buffers or node graph are inconsistent.
    #[error("{}: glTF: {msg}", file.display())]
    Gltf {
        /// File concerned.
        file: PathBuf,
        /// What was wrong.
        msg: String,
    },
    /// The path is not a regular file (a character or block device such as
    /// `/dev/zero`, a FIFO, a socket, a directory): refused before reading.
    #[error("{}: {kind}, not a regular file; refusing to read it (copy the data into a file first)", file.display())]
    NotRegularFile {
        /// File concerned.
        file: PathBuf,
        /// What it is instead.
        kind: String,
    },
    /// The file is larger than [`crate::MAX_INPUT_BYTES`].
    #[error("{}: {bytes} bytes, more than the input limit of {limit} bytes", file.display())]
    TooLarge {
        /// File concerned.
        file: PathBuf,
        /// Its size (or the bytes read before giving up).
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// A mesh or map handed to a writer/helper is inconsistent (index out of
    /// range, attribute length mismatch, values the format cannot encode).
    #[error("{}: invalid input: {msg}", file.display())]
    InvalidInput {
        /// File concerned (or `"<memory>"`).
        file: PathBuf,
        /// What was wrong.
        msg: String,
    },
}

impl MeshIoError {
    /// The file named by this error.
    pub fn file(&self) -> &std::path::Path {
        match self {
            MeshIoError::Io { file, .. }
            | MeshIoError::Parse { file, .. }
            | MeshIoError::Truncated { file, .. }
            | MeshIoError::HostileCount { file, .. }
            | MeshIoError::IndexOutOfRange { file, .. }
            | MeshIoError::NonFinite { file, .. }
            | MeshIoError::Unsupported { file, .. }
            | MeshIoError::UnknownFormat { file }
            | MeshIoError::Gltf { file, .. }
            | MeshIoError::InvalidInput { file, .. }
            | MeshIoError::NotRegularFile { file, .. }
            | MeshIoError::TooLarge { file, .. } => file,
        }
    }

    pub(crate) fn io(file: impl Into<PathBuf>, source: std::io::Error) -> Self {
        MeshIoError::Io {
            file: file.into(),
            source,
        }
    }

    pub(crate) fn parse(file: impl Into<PathBuf>, at: Location, msg: impl Into<String>) -> Self {
        MeshIoError::Parse {
            file: file.into(),
            at,
            msg: msg.into(),
        }
    }

    pub(crate) fn truncated(
        file: impl Into<PathBuf>,
        at: Location,
        msg: impl Into<String>,
    ) -> Self {
        MeshIoError::Truncated {
            file: file.into(),
            at,
            msg: msg.into(),
        }
    }

    pub(crate) fn unsupported(file: impl Into<PathBuf>, msg: impl Into<String>) -> Self {
        MeshIoError::Unsupported {
            file: file.into(),
            msg: msg.into(),
        }
    }

    pub(crate) fn invalid(file: impl Into<PathBuf>, msg: impl Into<String>) -> Self {
        MeshIoError::InvalidInput {
            file: file.into(),
            msg: msg.into(),
        }
    }
}

/// Result alias used throughout the crate.
pub type Result<T, E = MeshIoError> = std::result::Result<T, E>;

/// One line for a user: `e`'s message followed by its chain of causes
/// (`source()`), `": "`-separated, skipping every cause whose text the line
/// already contains. Why: error types whose message embeds their source
/// (e.g. [`MeshIoError::Io`] shows the OS error) and reporters that append
/// the chain (`anyhow`'s `{:#}`) otherwise print the same words twice. The
/// `adjmap` and `xtask` binaries print errors with it. Cost O(chain length ×
/// message length).
pub fn error_report(e: &(dyn std::error::Error + 'static)) -> String {
    let mut line = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let text = c.to_string();
        if !text.is_empty() && !line.contains(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
        cause = c.source();
    }
    line
}

#[cfg(test)]
mod tests {
    use super::{error_report, MeshIoError};

    #[derive(Debug)]
    struct Context(&'static str, MeshIoError);
    impl std::fmt::Display for Context {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(self.0)
        }
    }
    impl std::error::Error for Context {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.1)
        }
    }

    #[test]
    fn report_names_each_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
        let e = Context("cannot read mesh", MeshIoError::io("/x/a.off", io));
        assert_eq!(
            error_report(&e),
            "cannot read mesh: /x/a.off: I/O error: no such file"
        );
    }
}
