//! Bad configuration is an error that names the key (and for scenario files, the file), and
//! for joint names lists the valid ones; never a panic.

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{KvScale, PreparedCapture, Record, Scenario, SimConfig, run};
use std::path::Path;

fn capture() -> PreparedCapture {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
    PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap())
}

fn error(config: SimConfig) -> String {
    run(&capture(), &config, Record::default()).unwrap_err().to_string()
}

#[test]
fn unknown_joints_list_the_valid_names() {
    let e = error(SimConfig { uncontrolled: vec!["LeftHand".into(), "LeftHandd".into()], ..SimConfig::default() });
    assert!(e.starts_with("uncontrolled[1]: unknown joint `LeftHandd`; valid joint names: Hips, LHipJoint"), "{e}");
    let e = error(SimConfig { scale: vec![KvScale { joint: "rFoot".into(), kv: 1.2, frames: None }], ..SimConfig::default() });
    assert!(e.starts_with("scale[0].joint: unknown joint `rFoot`"), "{e}");
}

#[test]
fn bad_values_and_ranges_name_their_key() {
    assert!(error(SimConfig { order: Some(4), ..SimConfig::default() }).starts_with("order: must be odd"));
    assert!(error(SimConfig { kf: Some(-1.0), ..SimConfig::default() }).starts_with("kf: must be a positive"));
    let e = error(SimConfig { frames: Some([50, 20]), ..SimConfig::default() });
    assert!(e.starts_with("frames: [50, 20] is not a range"), "{e}");
    let e = error(SimConfig { scale: vec![KvScale { joint: "RightFoot".into(), kv: 1.2, frames: Some([100, 900]) }], ..SimConfig::default() });
    assert!(e.contains("scale[0].frames: [100, 900] is outside the capture's motion frames 1..=112"), "{e}");
    let e = error(SimConfig { masses: [("LeftFoot".to_string(), 0.0)].into(), ..SimConfig::default() });
    assert!(e.starts_with("masses.LeftFoot: must be a positive"), "{e}");
}

#[test]
fn joints_without_a_body_cannot_be_uncontrolled() {
    let e = error(SimConfig { uncontrolled: vec!["LHipJoint".into()], ..SimConfig::default() });
    assert!(e.contains("`LHipJoint` has no body of its own") && e.contains("name `Hips` instead"), "{e}");
}

#[test]
fn scenario_files_name_the_file_and_the_key() {
    let e = Scenario::parse("model = \"constrained\"\nkff = 2\n", Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.starts_with("s.toml: ") && e.contains("kff"), "{e}");
    let e = Scenario::parse("[[scale]]\njoint = \"A\"\nkv = 1\nframe = [1, 2]\n", Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.contains("frame"), "{e}");
    let e = Scenario::parse("model = \"ragdoll\"\n", Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.contains("ragdoll"), "{e}");
    let e = Scenario::parse("params = \"missing.json\"\n", Path::new("/nowhere/s.toml")).unwrap_err().to_string();
    assert!(e.starts_with("/nowhere/s.toml: params: /nowhere/missing.json: cannot read"), "{e}");
}
