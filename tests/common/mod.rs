//! Helpers for the end-to-end tests: run the built `mocapsim` binary, find captures.
// Each test file uses its own subset of these helpers.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A bundled capture.
pub fn fixture(name: &str) -> PathBuf {
    root().join("fixtures/bvh").join(name)
}

/// A file of the shared collection, or `None` (after saying so) when it is not beside the
/// checkout; `MOCAPSIM_REQUIRE_SHARED=1` makes its absence a failure.
pub fn shared(rel: &str) -> Option<PathBuf> {
    let p = root().join("../shared/data/bvh").join(rel);
    if p.exists() {
        return Some(p);
    }
    assert!(std::env::var_os("MOCAPSIM_REQUIRE_SHARED").is_none(), "{} is missing", p.display());
    eprintln!("skipping: {} not found", p.display());
    None
}

/// Runs `mocapsim` with `args`.
pub fn mocapsim<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_mocapsim")).args(args).current_dir(root()).output().expect("the mocapsim binary runs")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Parses a JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("JSON file written")).expect("valid JSON")
}
