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

impl Overwrite {
    /// `Allow` when `force` (a `--force` flag), else `Refuse`.
    pub fn if_forced(force: bool) -> Overwrite {
        if force { Overwrite::Allow } else { Overwrite::Refuse }
    }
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

/// Refuses `path` when it is one of `inputs`, or exists and `overwrite` is `Refuse`. [`write_file`]
/// checks this itself; call it to refuse before long work whose result would be written there.
pub fn check_destination(path: &Path, overwrite: Overwrite, inputs: &[&Path]) -> Result<(), OutputError> {
    if inputs.iter().any(|i| same_file(path, i)) {
        return Err(OutputError::IsInput(path.to_path_buf()));
    }
    if overwrite == Overwrite::Refuse && path.exists() {
        return Err(OutputError::Exists(path.to_path_buf()));
    }
    Ok(())
}

/// Writes `path` through `fill`, atomically. `inputs` are files that must never be replaced.
pub fn write_file<F>(path: &Path, overwrite: Overwrite, inputs: &[&Path], fill: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    check_destination(path, overwrite, inputs)?;
    let io_err = |source| OutputError::Io { path: path.to_path_buf(), source };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".mocapsim-").suffix(".tmp");
    if let Some(mode) = file_mode(path) {
        builder.permissions(mode);
    }
    let tmp = builder.tempfile_in(&dir).map_err(io_err)?;
    {
        let mut w = BufWriter::new(tmp.as_file());
        fill(&mut w).map_err(io_err)?;
        w.flush().map_err(io_err)?;
    }
    tmp.as_file().sync_all().map_err(io_err)?;
    match overwrite {
        Overwrite::Allow => tmp.persist(path).map(drop).map_err(|e| io_err(e.error)),
        Overwrite::Refuse => tmp
            .persist_noclobber(path)
            .map(drop)
            .map_err(|e| if e.error.kind() == io::ErrorKind::AlreadyExists { OutputError::Exists(path.to_path_buf()) } else { io_err(e.error) }),
    }
}

/// The mode the output gets: the replaced file's, or what `File::create` gives (0o666 less the
/// umask) instead of a temporary file's owner-only 0o600.
#[cfg(unix)]
fn file_mode(path: &Path) -> Option<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt;
    Some(std::fs::metadata(path).map_or_else(|_| std::fs::Permissions::from_mode(0o666), |m| m.permissions()))
}

#[cfg(not(unix))]
fn file_mode(_path: &Path) -> Option<std::fs::Permissions> {
    None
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

    #[cfg(unix)]
    #[test]
    fn outputs_get_the_mode_a_plain_create_gives_and_replacing_keeps_the_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::write(&plain, b"x").unwrap();
        let ours = dir.path().join("ours");
        write_bytes(&ours, Overwrite::Refuse, &[], b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&ours), mode(&plain));
        std::fs::set_permissions(&ours, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_bytes(&ours, Overwrite::Allow, &[], b"y").unwrap();
        assert_eq!(mode(&ours), 0o640);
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
