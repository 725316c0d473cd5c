//! `mocapsim compare` with the shipped kick scenarios (paper, Table 3): the scaled right leg
//! chain stands out against the head and arms by more than an order of magnitude.

mod common;
use common::*;

#[test]
fn a_harder_kick_changes_the_right_leg_far_more_than_head_and_arms() {
    let Some(capture) = shared("cmu/variants/martial_04_daz.bvh") else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp.json");
    let csv = dir.path().join("cmp.csv");
    let o = mocapsim([
        "compare",
        "examples/scenarios/kick_base.toml",
        "examples/scenarios/kick_harder.toml",
        capture.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&out);
    let joints = v["joints"].as_array().unwrap();
    let f = |n: &str| joints.iter().find(|j| j["name"] == n).unwrap()["force_sq_diff"].as_f64().unwrap();
    assert_eq!(joints[0]["name"], "rFoot");
    for leg in ["rFoot", "rShin", "rThigh"] {
        for other in ["head", "lHand", "rHand", "lForeArm", "rForeArm"] {
            assert!(f(leg) > 10.0 * f(other), "{leg} {} vs {other} {}", f(leg), f(other));
        }
    }
    assert!(joints[0].get("torque_sq_diff").is_some());
    assert!(std::fs::read_to_string(&csv).unwrap().starts_with("joint,force_sq_diff,torque_sq_diff\nrFoot,"));
}
