//! Why this exists: readers differ in what they forgive, so the export is checked by the
//! reference tool, the Khronos glTF validator, which must report no errors and no warnings for
//! both the .glb and the .gltf (embedded buffer) form.
//!
//! The validator is an npm package run by `node` through `validate.mjs` beside this file;
//! `scripts/install-gltf-validator.sh` installs it into `$MOCAPSIM_GLTF_VALIDATOR_DIR` or
//! `target/gltf-validator`. Without node or the package the test says so and passes, unless
//! `MOCAPSIM_REQUIRE_GLTF_VALIDATOR=1`, where that is a failure.

mod common;

use mocapsim_bvh::Capture;
use mocapsim_gltf::gltf_from_bvh;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The validator's folder, or `None` (after saying why) when node or the package is missing.
fn validator_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("MOCAPSIM_GLTF_VALIDATOR_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/gltf-validator"));
    let node = Command::new("node").arg("--version").output().is_ok_and(|o| o.status.success());
    let package = dir.join("node_modules/gltf-validator/package.json").is_file();
    let problem = match (node, package) {
        (true, true) => return Some(dir),
        (false, _) => "node is not installed".to_string(),
        (true, false) => format!("gltf-validator is not installed in {} (run scripts/install-gltf-validator.sh)", dir.display()),
    };
    if std::env::var("MOCAPSIM_REQUIRE_GLTF_VALIDATOR").is_ok_and(|v| v == "1") {
        panic!("MOCAPSIM_REQUIRE_GLTF_VALIDATOR=1 but {problem}");
    }
    eprintln!("skipping the glTF validator: {problem}");
    None
}

/// The validator's report on `file`.
fn report(dir: &Path, file: &Path) -> (serde_json::Value, String) {
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/validate.mjs");
    let out = Command::new("node").arg(&script).arg(dir).arg(file).output().expect("node runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "validate.mjs failed on {}:\n{stdout}\n{}", file.display(), String::from_utf8_lossy(&out.stderr));
    (serde_json::from_str(&stdout).expect("the report is JSON"), stdout)
}

/// Runs the validator on `file` and asserts a report with no errors and no warnings.
fn assert_valid(dir: &Path, file: &Path) {
    let (report, stdout) = report(dir, file);
    let issues = &report["issues"];
    let (errors, warnings) = (issues["numErrors"].as_u64(), issues["numWarnings"].as_u64());
    assert!(errors == Some(0) && warnings == Some(0), "the validator found problems in {}:\n{stdout}", file.display());
    let mut codes: Vec<&str> = issues["messages"].as_array().into_iter().flatten().filter_map(|m| m["code"].as_str()).collect();
    codes.dedup();
    eprintln!(
        "{}: 0 errors, 0 warnings, {} infos {codes:?}, {} hints ({} vertices, {} triangles)",
        file.display(),
        issues["numInfos"],
        issues["numHints"],
        report["info"]["totalVertexCount"],
        report["info"]["totalTriangleCount"],
    );
}

/// Exports `capture` as .glb and .gltf into a temporary folder and validates both.
fn validate(dir: &Path, name: &str, capture: &Capture) {
    let doc = gltf_from_bvh(&capture.kinematics(), &common::options(capture)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let tmp = tempfile::tempdir().unwrap();
    let glb = tmp.path().join(format!("{name}.glb"));
    let gltf = tmp.path().join(format!("{name}.gltf"));
    std::fs::write(&glb, doc.to_glb()).unwrap();
    std::fs::write(&gltf, doc.to_gltf_json()).unwrap();
    assert_valid(dir, &glb);
    assert_valid(dir, &gltf);
}

#[test]
fn exports_pass_the_khronos_validator() {
    let Some(dir) = validator_dir() else { return };
    validate(&dir, "141_02", &common::cmu_141_02());
    if let Some(capture) = common::shared(common::Z_UP) {
        validate(&dir, "pybvh_bvh_test1", &capture);
    }
}

#[test]
fn the_validator_run_does_catch_a_broken_file() {
    // Guards the harness itself: POSITION accessors without min/max must be reported.
    let Some(dir) = validator_dir() else { return };
    let capture = common::cmu_141_02();
    let doc = gltf_from_bvh(&capture.kinematics(), &common::options(&capture)).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&doc.to_gltf_json()).unwrap();
    for accessor in json["accessors"].as_array_mut().unwrap() {
        accessor.as_object_mut().unwrap().retain(|k, _| k != "min" && k != "max");
    }
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("broken.gltf");
    std::fs::write(&file, json.to_string()).unwrap();
    let (report, stdout) = report(&dir, &file);
    assert!(report["issues"]["numErrors"].as_u64().unwrap() > 0, "expected errors:\n{stdout}");
}
