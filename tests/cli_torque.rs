//! `simulate --controller torque` from the command line: the documented metrics keys are
//! written, and settings the mode cannot use are refused with exit 2, a message naming the key
//! and why, and no output written.

mod common;
use common::{fixture, json, mocapsim, stderr};

#[test]
fn a_torque_run_writes_the_physical_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let metrics = dir.path().join("m.json");
    let trace = dir.path().join("t.csv");
    let o = mocapsim([
        "simulate",
        fixture("02_01.bvh").to_str().unwrap(),
        "--controller",
        "torque",
        "--frames",
        "1:120",
        "--metrics",
        metrics.to_str().unwrap(),
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = json(&metrics);
    for key in ["force_mean_pct_weight", "force_max_pct_weight", "torque_mean_pct", "torque_max_pct"] {
        assert!(m["external_wrench"][key].is_number(), "external_wrench.{key} in {m}");
    }
    for who in ["sim", "capture"] {
        for key in ["penetration_mm", "float_mm", "skate_mm"] {
            assert!(m["plausibility"][who][key].is_number(), "plausibility.{who}.{key}");
        }
    }
    assert!(m["contact"]["mean_pct_weight"].as_f64().unwrap() > 50.0, "{}", m["contact"]);
    assert!(m["fell_at_frame"].is_null());
    assert_eq!(m["run"]["controller"], "torque");
    assert_eq!(m["run"]["residual"], true);
    assert_eq!(m["run"]["floor_fit"], "stance");
    let hip = m["joints"].as_array().unwrap().iter().find(|j| j["name"] == "LeftUpLeg").unwrap();
    assert!(hip["torque_rms_nm"].as_f64().unwrap() > 1.0 && hip["torque_peak_nm"].as_f64().unwrap() >= hip["torque_rms_nm"].as_f64().unwrap());
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("frame,time,joint,sq_err,err_mm,torque_nm,grf_n,external_force_n"));
    // The ground's reaction is in every row of a frame; a standing frame carries about M·g.
    let grf: f64 = lines.next().unwrap().split(',').nth(6).unwrap().parse().unwrap();
    assert!(grf > 100.0, "grf {grf} N");
}

#[test]
fn settings_the_torque_mode_cannot_use_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let metrics = dir.path().join("m.json");
    let scenario = dir.path().join("limits.toml");
    std::fs::write(&scenario, "controller = \"torque\"\n[max_torque]\nLeftKnee = 50.0\n").unwrap();
    let file = fixture("02_01.bvh");
    let cases: [(Vec<&str>, &str); 4] = [
        (vec!["--controller", "torque", "--model", "skeleton"], "controller: `torque` needs the constrained model (got `skeleton`)"),
        (vec!["--controller", "torque", "--body-mass", "0"], "body_mass: must be a positive number, got 0"),
        (vec!["--controller", "torque", "--max-torque=-3"], "torque_limit: must be a positive number"),
        (vec!["--scenario", scenario.to_str().unwrap()], "max_torque.LeftKnee: unknown joint `LeftKnee`"),
    ];
    for (flags, expected) in cases {
        let mut args = vec!["simulate", file.to_str().unwrap(), "--metrics", metrics.to_str().unwrap()];
        args.extend(flags.iter().copied());
        let o = mocapsim(&args);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{flags:?}: {}", stderr(&o));
        assert!(!metrics.exists(), "{flags:?} wrote the metrics");
    }
}
