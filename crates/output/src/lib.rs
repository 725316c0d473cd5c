//! Output files that never leave a partial result behind and never clobber what the user had
//! by accident.
//!
//! Everything is written to a temporary file in the destination's folder and renamed into place
//! only once complete, so a failure (or Ctrl-C) leaves either the old file or nothing.
//!
//! ```
//! use mocapsim_output::{write_file, Overwrite};
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("out.csv");
//! write_file(&path, Overwrite::Refuse, &[], |w| w.write_all(b"a,b\n")).unwrap();
//! assert!(write_file(&path, Overwrite::Refuse, &[], |w| w.write_all(b"x")).is_err());
//! assert_eq!(std::fs::read(&path).unwrap(), b"a,b\n");
//! ```

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Whether an existing destination may be replaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overwrite {
    /// Replace an existing file (atomically).
    Allow,
    /// Fail if the destination exists.
    Refuse,
}

/// Why an output file was not written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The destination is one of the inputs.
    #[error("{}: refusing to overwrite an input file", .0.display())]
    IsInput(PathBuf),
    /// The destination exists and overwriting was not allowed.
    #[error("{}: already exists (use --force to replace it)", .0.display())]
    Exists(PathBuf),
    /// Writing or renaming failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The destination.
        path: PathBuf,
        /// The reason.
        source: io::Error,
    },
}

/// True when `a` and `b` name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Writes `path` through `fill`, atomically. `inputs` are files that must never be replaced.
pub fn write_file<F>(path: &Path, overwrite: Overwrite, inputs: &[&Path], fill: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    if inputs.iter().any(|i| same_file(path, i)) {
        return Err(OutputError::IsInput(path.to_path_buf()));
    }
    if overwrite == Overwrite::Refuse && path.exists() {
        return Err(OutputError::Exists(path.to_path_buf()));
    }
    let io_err = |source| OutputError::Io { path: path.to_path_buf(), source };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tmp = tempfile::Builder::new().prefix(".mocapsim-").suffix(".tmp").tempfile_in(&dir).map_err(io_err)?;
    {
        let mut w = BufWriter::new(tmp.as_file());
        fill(&mut w).map_err(io_err)?;
        w.flush().map_err(io_err)?;
    }
    tmp.as_file().sync_all().map_err(io_err)?;
    match overwrite {
        Overwrite::Allow => tmp.persist(path).map(drop).map_err(|e| io_err(e.error)),
        Overwrite::Refuse => tmp.persist_noclobber(path).map(drop).map_err(|e| {
            if e.error.kind() == io::ErrorKind::AlreadyExists {
                OutputError::Exists(path.to_path_buf())
            } else {
                io_err(e.error)
            }
        }),
    }
}

/// Writes bytes to `path` atomically (see [`write_file`]).
pub fn write_bytes(path: &Path, overwrite: Overwrite, inputs: &[&Path], bytes: &[u8]) -> Result<(), OutputError> {
    write_file(path, overwrite, inputs, |w| w.write_all(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("keep.txt");
        std::fs::write(&path, b"old").unwrap();
        let err = write_file(&path, Overwrite::Allow, &[], |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("disk on fire"))
        });
        assert!(err.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("keep.txt")]);
    }

    #[test]
    fn inputs_are_never_overwritten_even_when_allowed() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.bvh");
        std::fs::write(&input, b"mocap").unwrap();
        let alias = dir.path().join(".").join("in.bvh");
        let err = write_bytes(&alias, Overwrite::Allow, &[&input], b"x").unwrap_err();
        assert!(matches!(err, OutputError::IsInput(_)));
        assert_eq!(std::fs::read(&input).unwrap(), b"mocap");
    }

    #[test]
    fn allow_replaces_and_refuse_keeps() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("o");
        write_bytes(&path, Overwrite::Refuse, &[], b"1").unwrap();
        assert!(matches!(write_bytes(&path, Overwrite::Refuse, &[], b"2"), Err(OutputError::Exists(_))));
        write_bytes(&path, Overwrite::Allow, &[], b"3").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"3");
    }
}
