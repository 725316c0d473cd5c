//! `mocapsim simulate` end to end: the metrics JSON interface, trace, plot, exported BVH and
//! simulated positions; scenarios and tuned parameters; never overwriting what the user had.

mod common;
use common::*;

#[test]
fn metrics_json_has_the_documented_keys_and_meets_the_targets() {
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("m.json");
    let t = dir.path().join("t.csv");
    let p = dir.path().join("e.png");
    let o = mocapsim([
        "simulate",
        fixture("12_01.bvh").to_str().unwrap(),
        "--metrics",
        m.to_str().unwrap(),
        "--trace",
        t.to_str().unwrap(),
        "--plot",
        p.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&m);
    for key in ["mean_sq_err", "var", "mpjpe_mm", "max_joint_gap_mm", "diverged", "diverged_at_frame", "cuts", "frames", "wall_seconds", "joints"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // The targets of the default run (docs/results.md, section 1); 12_01 measures 4.6e-6
    // units² and 0.45 mm.
    assert!(v["mean_sq_err"].as_f64().unwrap() <= 0.01);
    assert!(v["max_joint_gap_mm"].as_f64().unwrap() <= 1.0);
    assert_eq!(v["diverged"], false);
    assert!(v["diverged_at_frame"].is_null());
    assert_eq!(v["cuts"], serde_json::json!([]), "a clean capture has no cuts");
    assert_eq!(v["frames"], 522);
    assert_eq!(v["joints"].as_array().unwrap().len(), 31);
    assert!(v["joints"][0].get("name").is_some() && v["joints"][0].get("mean_sq_err").is_some() && v["joints"][0].get("var").is_some());
    let trace = std::fs::read_to_string(&t).unwrap();
    // The documented columns first (tools read them by position), then the physics columns.
    assert_eq!(trace.lines().next(), Some("frame,time,joint,sq_err,err_mm,torque_nm,grf_n,external_force_n"));
    assert_eq!(trace.lines().count(), 1 + 522 * 31);
    assert!(std::fs::read(&p).unwrap().starts_with(b"\x89PNG"));
    let table = stdout(&o);
    assert!(table.contains("mean squared error ē²ρ") && table.contains("LeftUpLeg"), "{table}");
}

#[test]
fn same_inputs_give_identical_metrics() {
    let run = || {
        let o = mocapsim(["simulate", fixture("141_02.bvh").to_str().unwrap(), "--json"]);
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v.as_object_mut().unwrap().remove("wall_seconds");
        v
    };
    assert_eq!(run(), run());
}

#[test]
fn exported_bvh_and_positions_round_trip_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let bvh = dir.path().join("sim.bvh");
    let csv = dir.path().join("sim.csv");
    let m = dir.path().join("m.json");
    let f = fixture("141_02.bvh");
    let o = mocapsim([
        "simulate",
        f.to_str().unwrap(),
        "--model",
        "skeleton",
        "--out",
        bvh.to_str().unwrap(),
        "--positions-out",
        csv.to_str().unwrap(),
        "--metrics",
        m.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Millimetres per BVH unit, as the run reports it (CMU units are 0.056444 m).
    let mm_per_unit = json(&m)["run"]["metres_per_unit"].as_f64().unwrap() * 1000.0;
    // The exported file's own positions match the simulated positions, row for row.
    let simulated = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(simulated.lines().next(), Some("frame,time,joint,x,y,z"));
    // A row per simulated frame (1..=112) and joint: rows to compare, not an empty pass.
    assert_eq!(simulated.lines().count(), 1 + 112 * 31);
    let worst_mm = |bvh: &std::path::Path| {
        let exported = stdout(&mocapsim(["positions", bvh.to_str().unwrap()]));
        assert_eq!(exported.lines().count(), simulated.lines().count());
        let mut worst: f64 = 0.0;
        for (a, b) in exported.lines().zip(simulated.lines()).skip(1) {
            let (a, b): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
            assert_eq!(a[..3], b[..3]);
            for k in 3..6 {
                worst = worst.max((a[k].parse::<f64>().unwrap() - b[k].parse::<f64>().unwrap()).abs());
            }
        }
        worst * mm_per_unit
    };
    let translating = |bvh: &std::path::Path| std::fs::read_to_string(bvh).unwrap().matches("Xposition").count();
    // The default export gives the joints the skeleton model's parted capsules moved off the
    // rig translation channels: within 0.5 mm (the CSV's 6 decimals on top).
    let exact = worst_mm(&bvh);
    assert!(exact < 0.51, "exact export within 0.5 mm: {exact} mm");
    assert!(translating(&bvh) > 1, "joints besides the root translate");
    // `--export-joints rigid` keeps every OFFSET: 2.7 mm measured, since the skeleton model's
    // unlinked capsules start up to 3.9 mm off their parent's end (sim/tests/export.rs).
    let rigid = dir.path().join("rigid.bvh");
    let o = mocapsim(["simulate", f.to_str().unwrap(), "--model", "skeleton", "--export-joints", "rigid", "--out", rigid.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(translating(&rigid), 1, "the root alone translates");
    // The choice means nothing without an export: refused, naming the flag it needs.
    let alone = mocapsim(["simulate", f.to_str().unwrap(), "--export-joints", "rigid"]);
    assert_eq!(alone.status.code(), Some(2));
    assert!(stderr(&alone).contains("--out"), "{}", stderr(&alone));
    let rigid_mm = worst_mm(&rigid);
    assert!(rigid_mm > exact && rigid_mm < 5.0, "rigid export within 5 mm: {rigid_mm} mm");
    // Never over the input, never over an existing file without --force.
    let again = mocapsim(["simulate", f.to_str().unwrap(), "--out", bvh.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
    assert!(stderr(&again).contains("already exists"));
    let over_input = mocapsim(["simulate", f.to_str().unwrap(), "--out", f.to_str().unwrap(), "--force"]);
    assert_eq!(over_input.status.code(), Some(2));
    assert!(stderr(&over_input).contains("refusing to overwrite an input file"));
    assert!(mocapsim(["simulate", f.to_str().unwrap(), "--out", bvh.to_str().unwrap(), "--force"]).status.success());
}

#[test]
fn scenarios_from_the_examples_run_on_cmu_captures() {
    for scenario in ["asymmetric", "zombie"] {
        let s = root().join(format!("examples/scenarios/{scenario}.toml"));
        let o = mocapsim(["simulate", fixture("02_01.bvh").to_str().unwrap(), "--scenario", s.to_str().unwrap(), "--json"]);
        assert!(o.status.success(), "{scenario}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["diverged"], false, "{scenario}");
    }
}

#[test]
fn a_scenario_with_an_unknown_joint_names_the_file_key_and_valid_names() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("typo.toml");
    std::fs::write(&s, "uncontrolled = [\"LeftHnd\"]\n").unwrap();
    let o = mocapsim(["simulate", fixture("02_01.bvh").to_str().unwrap(), "--scenario", s.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let msg = stderr(&o);
    assert!(msg.contains("typo.toml: uncontrolled[0]: unknown joint `LeftHnd`; valid joint names: Hips,"), "{msg}");
    std::fs::write(&s, "modle = \"skeleton\"\n").unwrap();
    let msg = stderr(&mocapsim(["simulate", fixture("02_01.bvh").to_str().unwrap(), "--scenario", s.to_str().unwrap()]));
    assert!(msg.contains("typo.toml") && msg.contains("modle"), "{msg}");
}

#[test]
fn a_diverged_run_says_so_and_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("m.json");
    let o = mocapsim(["simulate", fixture("02_01.bvh").to_str().unwrap(), "--controller", "paper", "--kf", "5000", "--metrics", m.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(3));
    assert!(stdout(&o).contains("DIVERGED at frame"));
    let v = json(&m);
    assert_eq!(v["diverged"], true);
    assert!(v["diverged_at_frame"].as_u64().is_some());
}

/// A capture with cuts (salsa_10_daz: a limb thrown away at frame 357, where the defaults
/// diverged before runs knew cuts) simulates: each cut is named in a warning on stderr, listed
/// in the JSON and the table, and the run neither diverges nor opens its joints.
#[test]
fn a_capture_with_cuts_simulates_and_names_them() {
    let Some(salsa) = shared("cmu/variants/salsa_10_daz.bvh") else { return };
    let o = mocapsim(["simulate", salsa.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cuts: Vec<u64> = v["cuts"].as_array().unwrap().iter().map(|c| c.as_u64().unwrap()).collect();
    assert!(cuts.contains(&357), "{cuts:?}");
    for c in &cuts {
        assert!(stderr(&o).contains(&format!("warning: {}: frame {c} is a cut", salsa.display())), "{}", stderr(&o));
    }
    assert_eq!(v["diverged"], false);
    assert!(v["max_joint_gap_mm"].as_f64().unwrap() <= 1.0);
    let table = mocapsim(["simulate", salsa.to_str().unwrap()]);
    assert!(stdout(&table).contains("cuts                    frames 258, 318, 357"), "{}", stdout(&table));
}
