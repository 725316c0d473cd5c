//! The real backend on a real capture: what the viewer draws matches the simulator's run.

use mocapsim_sim::{BodyModel, SimConfig};
use mocapsim_viewer::backend::Backend;
use mocapsim_viewer::playback::PlacedShape;
use mocapsim_viewer::settings;
use mocapsim_viewer::sim_backend::{CaptureSource, SimBackend};

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");

fn backend() -> SimBackend {
    SimBackend::load(CaptureSource::new(FIXTURE), &SimConfig::default()).expect("load the fixture")
}

#[test]
fn playback_is_a_y_up_metre_figure_standing_on_the_ground() {
    let backend = backend();
    let info = backend.capture_info();
    assert_eq!(info.joint_names.len(), 31);
    assert!(info.frame_time > 0.0);
    let p = backend.simulate(&SimConfig::default(), &|_| {}).expect("simulate");
    assert_eq!(p.validate(), Ok(()));
    assert_eq!(p.joint_names, info.joint_names);
    // Frames 1..=112 (frame 0 is the T-pose the capture drops).
    assert_eq!(p.first_frame, 1);
    assert_eq!(p.num_frames(), 112);
    assert_eq!(p.diverged_at, None);
    // A person, in metres, Y up, feet near the ground plane. 141_02's figure is 1.35 m tall to
    // its head's End Site (`mocapsim info`); its joints span about 1.26 m at most, less mid-stride.
    let floor = p.floor_height.expect("the ground is on by default");
    let mut tallest = 0.0f32;
    for frame in &p.ghost {
        let lo = frame.iter().map(|v| v.y).fold(f32::INFINITY, f32::min);
        let hi = frame.iter().map(|v| v.y).fold(f32::NEG_INFINITY, f32::max);
        assert!((0.9..2.2).contains(&(hi - lo)), "figure height {} m", hi - lo);
        assert!(lo > floor - 0.05 && lo < floor + 0.3, "lowest joint {lo} m, ground {floor} m");
        tallest = tallest.max(hi - lo);
    }
    assert!((1.15..2.2).contains(&tallest), "tallest frame {tallest} m");
    // The bodies follow the ghost: every body is close to its joint's mocap position.
    let mut capsules = 0;
    for (frame, bodies) in p.bodies.iter().enumerate() {
        for (b, body) in bodies.iter().enumerate() {
            let joint = p.ghost[frame][p.body_joint[b]];
            let (a, end, radius) = body.segment();
            assert!(radius > 0.0 && radius < 0.3, "radius {radius} m");
            let near = a.distance(joint).min(end.distance(joint));
            assert!(near < 0.25, "frame {frame} body {b} is {near} m from its joint");
            capsules += usize::from(matches!(body, PlacedShape::Capsule { .. }));
        }
    }
    assert!(capsules > 0, "the constrained model has capsules");
    // The errors are the run's: the first frame starts on the capture.
    assert!(p.mean_sq_error(0).expect("error") < 1e-3);
    assert!((1..p.num_frames()).any(|i| p.mean_sq_error(i).expect("error") > 0.0));
}

#[test]
fn settings_change_the_run() {
    let backend = backend();
    let base = backend.simulate(&SimConfig::default(), &|_| {}).expect("simulate");
    let independent = SimConfig { model: BodyModel::Independent, ..SimConfig::default() };
    let spheres = backend.simulate(&independent, &|_| {}).expect("simulate");
    assert!(spheres.bodies[0].iter().all(|b| matches!(b, PlacedShape::Sphere { .. })));
    let mut loose = SimConfig::default();
    settings::set_controlled(&mut loose, "LeftHand", false);
    let other = backend.simulate(&loose, &|_| {}).expect("simulate");
    assert_ne!(base.bodies, other.bodies);
    // Unknown joints are the simulator's clear error, not a panic.
    let mut bad = SimConfig::default();
    settings::set_locked(&mut bad, "NoSuchJoint", true);
    let err = backend.simulate(&bad, &|_| {}).expect_err("unknown joint accepted");
    assert!(err.contains("NoSuchJoint"), "{err}");
}

#[test]
fn metrics_json_has_the_simulate_layout() {
    let backend = backend();
    let json = backend.metrics_json(&SimConfig::default()).expect("metrics");
    let doc: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
    for key in ["mean_sq_err", "mpjpe_mm", "diverged", "joints", "file", "run"] {
        assert!(doc.get(key).is_some(), "missing {key} in {json}");
    }
    assert_eq!(doc["run"]["model"], "constrained");
    assert!(doc["file"].as_str().expect("file").ends_with("141_02.bvh"));
}

#[test]
fn scenarios_round_trip_and_never_replace_the_capture() {
    let backend = backend();
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("s.toml");
    let mut config = SimConfig { kf: Some(30.0), order: Some(5), ..SimConfig::default() };
    settings::set_mass(&mut config, "Hips", 10.0, true);
    settings::set_kv_scale(&mut config, "Head", 0.5);
    settings::set_locked(&mut config, "LeftHand", true);
    backend.save_scenario(&config, &path).expect("save");
    assert_eq!(backend.load_scenario(&path).expect("load"), config);
    std::fs::write(&path, "kff = 1\n").expect("write");
    assert!(backend.load_scenario(&path).expect_err("typo accepted").contains("kff"));
    let err = backend.save_scenario(&config, FIXTURE.as_ref()).expect_err("overwrote the capture");
    assert!(err.contains("input"), "{err}");
}

#[test]
fn exported_bvh_is_a_readable_capture_of_the_run() {
    let backend = backend();
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("sim.bvh");
    backend.export_bvh(&SimConfig::default(), &path).expect("export");
    let back = mocapsim_bvh::Capture::load(&path, mocapsim_bvh::CaptureOptions::default()).expect("the export parses");
    assert_eq!(back.bvh.skeleton.joint_indices().count(), 31);
    let original = mocapsim_bvh::Capture::load(FIXTURE, mocapsim_bvh::CaptureOptions::default()).expect("fixture");
    assert_eq!(back.bvh.motion.frame_count(), original.bvh.motion.frame_count());
    let err = backend.export_bvh(&SimConfig::default(), FIXTURE.as_ref()).expect_err("overwrote the capture");
    assert!(err.contains("input"), "{err}");
}

#[test]
fn simulating_reports_the_runs_progress() {
    let backend = backend();
    let seen = std::sync::Mutex::new(Vec::new());
    backend.simulate(&SimConfig::default(), &|p| seen.lock().unwrap().push(p)).expect("simulate");
    let seen = seen.into_inner().unwrap();
    assert!(seen.iter().filter(|p| **p > 0.0 && **p < 1.0).count() >= 10, "only {seen:?}");
    assert_eq!(seen.last(), Some(&1.0));
}
