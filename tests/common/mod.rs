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

/// The validator's folder, as `scripts/install-gltf-validator.sh` installs it, or `None`.
pub fn gltf_validator() -> Option<PathBuf> {
    let dir = std::env::var_os("MOCAPSIM_GLTF_VALIDATOR_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target/gltf-validator"));
    let ok = Command::new("node").arg("--version").output().is_ok_and(|o| o.status.success())
        && dir.join("node_modules/gltf-validator/package.json").is_file();
    if !ok {
        assert!(
            std::env::var("MOCAPSIM_REQUIRE_GLTF_VALIDATOR").map_or(true, |v| v != "1"),
            "MOCAPSIM_REQUIRE_GLTF_VALIDATOR=1 but the validator is not installed in {}",
            dir.display()
        );
        eprintln!("skipping the glTF validator: not installed in {} (scripts/install-gltf-validator.sh)", dir.display());
        return None;
    }
    Some(dir)
}

/// Asserts that the Khronos validator in `dir` reports no error and no warning on `file`.
pub fn assert_gltf_valid(dir: &Path, file: &Path) {
    let script = root().join("crates/gltf/tests/validate.mjs");
    let out = Command::new("node").arg(script).arg(dir).arg(file).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let report: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    assert_eq!(report["issues"]["numErrors"], 0, "{text}");
    assert_eq!(report["issues"]["numWarnings"], 0, "{text}");
}
