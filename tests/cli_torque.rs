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
        for key in ["penetration_mm", "penetration_frames", "penetration_max_mm", "float_mm", "skate_mm"] {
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

/// `info` shows the floors a run would stand on, and they are the ones `simulate` uses: the
/// stance fit (the torque controller's default) and the lowest joint (the paper's controllers').
#[test]
fn info_shows_the_floors_that_simulate_stands_on() {
    let file = fixture("12_01.bvh");
    let o = mocapsim(["info", file.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let info: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let stance = &info["floor"]["stance"];
    assert_eq!(stance["fit"], "stance", "12_01 has stance points: {stance}");
    assert!(stance["stance_points"].as_u64().unwrap() >= 10);
    assert!(stance["tilt_deg"].as_f64().unwrap() > 0.0, "12_01's floor is fitted tilted: {stance}");
    assert_eq!(info["floor"]["lowest"]["tilt_deg"], 0.0);
    for (fit, expected) in [("stance", stance), ("lowest", &info["floor"]["lowest"])] {
        let o = mocapsim(["simulate", file.to_str().unwrap(), "--floor-fit", fit, "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let run = &serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()["run"];
        assert_eq!(run["floor_normal"], expected["normal"], "--floor-fit {fit}");
        assert_eq!(run["floor"], expected["height_at_start"], "--floor-fit {fit}");
        let tilt = run["floor_tilt_deg"].as_f64().unwrap();
        assert!((tilt - expected["tilt_deg"].as_f64().unwrap()).abs() < 1e-9, "--floor-fit {fit}: {tilt}");
    }
    let text = String::from_utf8(mocapsim(["info", file.to_str().unwrap()]).stdout).unwrap();
    assert!(text.contains("floor stance: at +Y = ") && text.contains("stance points"), "{text}");
}
