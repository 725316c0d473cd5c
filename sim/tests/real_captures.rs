//! The default simulation on real CMU captures: the constrained skeleton under the `pd`
//! controller stays within a millimetre at every link, tracks the capture far inside the
//! target (ē²ρ ≤ 0.01 BVH units²), never diverges, and its error does not grow over the
//! capture. Runs on the bundled captures always, and on the shared collection when present.

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{BodyModel, ControllerKind, PreparedCapture, Record, SimConfig, run};
use std::path::PathBuf;

fn load(path: &std::path::Path) -> PreparedCapture {
    PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap())
}

fn bundled() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/bvh");
    ["141_02.bvh", "02_01.bvh", "12_01.bvh"].iter().map(|f| dir.join(f)).collect()
}

fn shared_cmu() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/bvh/cmu");
    if !dir.is_dir() {
        assert!(std::env::var_os("MOCAPSIM_REQUIRE_SHARED").is_none(), "{} is missing", dir.display());
        eprintln!("skipping the shared CMU captures: {} not found", dir.display());
        return Vec::new();
    }
    ["01_01.bvh", "01_14.bvh"].iter().map(|f| dir.join(f)).collect()
}

#[test]
fn default_constrained_skeleton_meets_the_targets_on_cmu_captures() {
    for path in bundled().into_iter().chain(shared_cmu()) {
        let capture = load(&path);
        let out = run(&capture, &SimConfig::default(), Record::default()).unwrap();
        let m = &out.metrics;
        let name = path.display();
        assert!(!m.diverged, "{name}");
        // The targets of the default run (docs/results.md, section 1); these files measure
        // 4.6e-6 to 2.5e-4 units² and 0.25 to 0.52 mm.
        assert!(m.mean_sq_err <= 0.01, "{name}: ē²ρ = {}", m.mean_sq_err);
        let gap = m.max_joint_gap_mm.unwrap();
        assert!(gap <= 1.0, "{name}: joint gap {gap} mm");
        // Flat over time: the typical (median) error of the last third is not worse than the
        // first third's by more than noise; glitch frames of a capture do not count as growth.
        // 3×: 01_14's faster last third measures 2.8×; 1e-5 units² is an error of 0.18 mm at
        // CMU scale (√1e-5 × 56.4 mm), below which a change is noise (02_01: 1.7e-6 → 1.0e-5).
        assert!(m.growth.last_third_median <= 3.0 * m.growth.first_third_median + 1e-5, "{name}: {:?}", m.growth);
        // CMU's unit, from the unit table of `mocapsim_bvh::guess_units`.
        assert_eq!(out.info.unit_scale, 0.056444, "{name}: CMU units are guessed");
        assert_eq!(out.info.merged_joints.len(), 10, "{name}: CMU's zero-length bones");
    }
}

#[test]
fn the_papers_law_in_metres_drifts_under_gravity_and_the_pd_law_does_not() {
    let capture = load(&bundled()[2]);
    let paper = SimConfig { controller: ControllerKind::Paper, ground: false, ..SimConfig::default() };
    let p = run(&capture, &paper, Record::default()).unwrap().metrics;
    let d = run(&capture, &SimConfig::default(), Record::default()).unwrap().metrics;
    // The paper's law lags g/Kf = 0.41 m/s, 7.2 units/s: 31 units behind after 4.35 s, a mean
    // of 31²/3 ≈ 320 units² (measured 320, against pd's 4.6e-6); 100× is a floor far below.
    assert!(p.mean_sq_err > 100.0 * d.mean_sq_err, "paper {} vs pd {}", p.mean_sq_err, d.mean_sq_err);
    // A lag growing linearly grows the squared error ~t²: the last third's median measures 26×
    // the first's, and the flatness bound of the pd test above is 3×.
    assert!(p.growth.last_third_median > 3.0 * p.growth.first_third_median, "{:?}", p.growth);
}

#[test]
fn zero_length_joints_share_their_parents_point_and_error() {
    let capture = load(&bundled()[0]);
    for model in [BodyModel::Independent, BodyModel::Skeleton, BodyModel::Constrained] {
        let out = run(&capture, &SimConfig { model, ..SimConfig::default() }, Record::default()).unwrap();
        let err = |n: &str| out.metrics.joints.iter().find(|j| j.name == n).unwrap().mean_sq_err;
        assert_eq!(err("LHipJoint").to_bits(), err("Hips").to_bits(), "{model:?}");
        assert_eq!(err("LeftShoulder").to_bits(), err("Spine1").to_bits(), "{model:?}");
        assert_eq!(out.info.bodies, 21, "{model:?}");
    }
}

#[test]
fn absurd_gains_diverge_and_say_where() {
    let capture = load(&bundled()[1]);
    let config = SimConfig { controller: ControllerKind::Paper, kf: Some(5000.0), ..SimConfig::default() };
    let m = run(&capture, &config, Record::default()).unwrap().metrics;
    assert!(m.diverged);
    let at = m.diverged_at_frame.unwrap();
    // The first file frame is the start; every later one is stepped and may diverge.
    let file_frames = capture.file_frames();
    assert!((file_frames.start + 1..file_frames.end).contains(&at), "{at} outside {file_frames:?}");
    assert!(m.frames < file_frames.len() - 1, "the run stopped at the divergence");
    assert!(m.mean_sq_err.is_finite());
}

#[test]
fn the_ground_holds_the_papers_sinking_figure_up() {
    // Under real gravity the paper's law sinks by g/Kf per second, 31 units over this capture
    // (see above); the floor stops the feet. A joint point stays a body radius above the
    // plane, less a few percent that Rapier's contacts may sink, and 0.5 units (28 mm) of
    // slack against that 31 (the lowest point measures 0.08 units under the radius).
    let capture = load(&bundled()[2]);
    let config = SimConfig { controller: ControllerKind::Paper, ..SimConfig::default() };
    let out = run(&capture, &config, Record { poses: true, ..Record::default() }).unwrap();
    let plane = out.info.ground_plane.unwrap();
    let radius = out.poses[0][0].radius;
    for (k, frame) in out.positions.iter().enumerate() {
        for (j, p) in frame.iter().enumerate() {
            assert!(p.y > plane + radius - 0.05 * radius - 0.5, "frame {k} joint {j} at {} below the ground {plane}", p.y);
        }
    }
}
