//! `simulate --out result.glb` (or `.gltf`) writes the simulated motion as glTF 2.0 that the
//! Khronos validator accepts without errors or warnings, with one node per joint and one
//! animation over the simulated frames. (The writer's own tests compare its animated joints
//! with the BVH's forward kinematics to 1 mm; the BVH export tests compare those with the
//! simulated positions; this file checks the command's wiring.)

mod common;
use common::{fixture, mocapsim, root, stderr};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The validator's folder, as `scripts/install-gltf-validator.sh` installs it, or `None`.
fn validator() -> Option<PathBuf> {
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

fn assert_valid(dir: &Path, file: &Path) {
    let script = root().join("crates/gltf/tests/validate.mjs");
    let out = Command::new("node").arg(script).arg(dir).arg(file).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let report: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    assert_eq!(report["issues"]["numErrors"], 0, "{text}");
    assert_eq!(report["issues"]["numWarnings"], 0, "{text}");
}

#[test]
fn simulate_writes_glb_and_gltf_that_the_validator_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("run.glb");
    let gltf = dir.path().join("run.gltf");
    for out in [&glb, &gltf] {
        let o = mocapsim(["simulate", fixture("141_02.bvh").to_str().unwrap(), "--frames", "1:60", "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let bytes = std::fs::read(&glb).unwrap();
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize, bytes.len());
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&gltf).unwrap()).unwrap();
    let names: Vec<&str> = json["nodes"].as_array().unwrap().iter().filter_map(|n| n["name"].as_str()).collect();
    assert!(names.contains(&"Hips") && names.contains(&"LeftToeBase"), "{names:?}");
    let anim = &json["animations"][0];
    let times = &json["accessors"][anim["samplers"][0]["input"].as_u64().unwrap() as usize];
    // Frames 1..=60 simulated: 60 keys from t = 0 over 59 frame times of 1/60 s.
    assert_eq!(times["count"], 60);
    assert!((times["max"][0].as_f64().unwrap() - 59.0 / 60.0).abs() < 1e-3, "{times}");
    if let Some(v) = validator() {
        assert_valid(&v, &glb);
        assert_valid(&v, &gltf);
    }
}
