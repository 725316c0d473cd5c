//! Error types: every parse error names the file, line and column, what was expected and what
//! was found, so a user can open the file at the exact spot.

use std::fmt;
use std::path::PathBuf;

/// A syntax or consistency error at a position in a BVH text.
///
/// Displays as `file:line:column: expected …, found …`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// The file name (or `<input>` for text that came from memory).
    pub source_name: String,
    /// 1-based line number.
    pub line: usize,
    /// 1-based column (in bytes) on that line.
    pub column: usize,
    /// What the parser expected at this point.
    pub expected: String,
    /// What it found instead.
    pub found: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: expected {}, found {}", self.source_name, self.line, self.column, self.expected, self.found)
    }
}

impl std::error::Error for ParseError {}

/// Anything that can go wrong reading a BVH file.
#[derive(Debug, thiserror::Error)]
pub enum BvhError {
    /// The file could not be read.
    #[error("{}: cannot read file: {source}", path.display())]
    Io {
        /// The file that failed.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not valid BVH.
    #[error(transparent)]
    Parse(#[from] ParseError),
}

impl BvhError {
    /// The parse error, when this is one.
    pub fn as_parse(&self) -> Option<&ParseError> {
        match self {
            BvhError::Parse(e) => Some(e),
            BvhError::Io { .. } => None,
        }
    }
}
