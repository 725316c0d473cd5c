//! `mocapsim info` and `mocapsim positions` on real captures, and what bad input gets: a
//! located message, exit code 2, no panic and no partial output file.

mod common;
use common::*;

#[test]
fn info_reports_the_cmu_t_pose_units_and_hierarchy() {
    let o = mocapsim(["info", fixture("141_02.bvh").to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["frames"], 113);
    assert_eq!(v["joint_count"], 31);
    assert_eq!(v["end_site_count"], 7);
    assert_eq!(v["channel_count"], 96);
    assert_eq!(v["tpose"]["detected"], true);
    assert_eq!(v["tpose"]["dropped"], true);
    assert_eq!(v["first_frame"], 1);
    assert_eq!(v["units"]["metres_per_unit"], 0.056444);
    assert_eq!(v["up_axis"], "+Y");
    assert_eq!(v["joints"][0]["position_channels"], "replace");
    let text = stdout(&mocapsim(["info", fixture("141_02.bvh").to_str().unwrap()]));
    assert!(text.contains("T-pose:      frame 0 detected, dropped") && text.contains("CMU units"), "{text}");
}

/// `info` lists the bodies and links a default `simulate` builds, and which joints share a
/// body (CMU's zero-length bones: the hips carry both hip joints and the lower back), the
/// same plan `simulate` reports.
#[test]
fn info_lists_the_bodies_which_joints_share_one_and_the_links() {
    let file = fixture("02_01.bvh");
    let o = mocapsim(["info", file.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let plan = &v["plan"];
    let bodies = plan["bodies"].as_array().unwrap();
    let links = plan["links"].as_array().unwrap();
    let run = mocapsim(["simulate", file.to_str().unwrap(), "--frames", "1:3", "--json"]);
    let run: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(bodies.len() as u64, run["run"]["bodies"].as_u64().unwrap());
    assert_eq!(links.len() as u64, run["run"]["links"].as_u64().unwrap());
    let hips = bodies.iter().find(|b| b["joint"] == "Hips").unwrap();
    assert_eq!(hips["shape"], "sphere");
    assert_eq!(hips["joints"], serde_json::json!(["Hips", "LHipJoint", "RHipJoint", "LowerBack"]));
    // Every joint's simulated position is on exactly one body.
    let carried: Vec<&str> = bodies.iter().flat_map(|b| b["joints"].as_array().unwrap()).map(|j| j.as_str().unwrap()).collect();
    assert_eq!(carried.len() as u64, v["joint_count"].as_u64().unwrap());
    let thigh = links.iter().find(|l| l["child"] == "LeftUpLeg").unwrap();
    assert_eq!((thigh["joint"].as_str(), thigh["parent"].as_str(), thigh["kind"].as_str()), (Some("LHipJoint"), Some("Hips"), Some("spherical")));
    let text = stdout(&mocapsim(["info", file.to_str().unwrap()]));
    assert!(text.contains("the body of Hips also carries LHipJoint, RHipJoint, LowerBack"), "{text}");
}

#[test]
fn positions_csv_layout_and_t_pose_choice() {
    let o = mocapsim(["positions", fixture("141_02.bvh").to_str().unwrap()]);
    assert!(o.status.success());
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("frame,time,joint,x,y,z"));
    assert!(lines.next().unwrap().starts_with("1,0.0166667,Hips,-25.0203,15.3919,-4.9147"));
    assert_eq!(text.lines().count(), 1 + 112 * 31);
    let kept = stdout(&mocapsim(["positions", fixture("141_02.bvh").to_str().unwrap(), "--tpose", "keep"]));
    assert_eq!(kept.lines().count(), 1 + 113 * 31);
    assert!(kept.lines().nth(1).unwrap().starts_with("0,0,Hips,"));
    let ends = stdout(&mocapsim(["positions", fixture("141_02.bvh").to_str().unwrap(), "--end-sites"]));
    assert!(ends.contains(",LeftToeBase_End,"));
}

#[test]
fn positions_json_and_out_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.json");
    let o = mocapsim(["positions", fixture("02_01.bvh").to_str().unwrap(), "--json", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&out);
    assert_eq!(v["joints"].as_array().unwrap().len(), 31);
    assert_eq!(v["frames"].as_array().unwrap().len(), 343);
    assert_eq!(v["frames"][0]["frame"], 1);
}

#[test]
fn positions_out_replaces_an_existing_file_only_with_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.csv");
    let f = fixture("141_02.bvh");
    let (f, o) = (f.to_str().unwrap(), out.to_str().unwrap());
    std::fs::write(&out, "keep me\n").unwrap();
    let refused = mocapsim(["positions", f, "--out", o]);
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    let msg = stderr(&refused);
    assert!(msg.contains(&format!("{o}: already exists (use --force to replace it)")), "{msg}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me\n", "left unchanged");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left behind");
    let forced = mocapsim(["positions", f, "--out", o, "--force"]);
    assert!(forced.status.success(), "{}", stderr(&forced));
    let written = std::fs::read_to_string(&out).unwrap();
    assert_eq!(written, stdout(&mocapsim(["positions", f])), "replaced by the positions");
    assert!(written.starts_with("frame,time,joint,x,y,z\n"));
}

#[test]
fn malformed_input_is_a_located_error_with_exit_code_2_and_no_output_file() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.bvh");
    std::fs::write(&bad, "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n}\n").unwrap();
    let out = dir.path().join("out.csv");
    let o = mocapsim(["positions", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let msg = stderr(&o);
    assert!(msg.contains(&format!("{}:5:1: expected OFFSET value 3 of 3 (a number), found `}}`", bad.display())), "{msg}");
    assert!(!msg.contains("panicked"));
    assert!(!out.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left behind");
    let missing = mocapsim(["info", dir.path().join("nope.bvh").to_str().unwrap()]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("nope.bvh: cannot read file"));
}

#[test]
fn every_shared_malformed_file_exits_2_without_panicking() {
    let Some(dir) = shared("malformed") else { return };
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let o = mocapsim(["info", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", path.display());
        let msg = stderr(&o);
        assert!(msg.contains(&format!("{}:", path.display())) && msg.contains(": expected ") && !msg.contains("panicked"), "{msg}");
    }
}

#[test]
fn every_well_formed_shared_file_gets_info() {
    let Some(dir) = shared("") else { return };
    for sub in ["cmu", "cmu/variants", "other"] {
        for entry in std::fs::read_dir(dir.join(sub)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "bvh") {
                let o = mocapsim(["info", path.to_str().unwrap(), "--json"]);
                assert!(o.status.success(), "{}: {}", path.display(), stderr(&o));
            }
        }
    }
}
