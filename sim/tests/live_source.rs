//! The frame-by-frame API fed like a live source (positions and rotations only, no
//! velocities) tracks about as well as the whole-file run with central differences.

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{JointFrame, PreparedCapture, Record, SimConfig, Simulation, run};

#[test]
fn a_live_source_without_velocities_is_tracked() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/12_01.bvh");
    let capture = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
    let config = SimConfig::default();
    for rotations in [true, false] {
        let frame = |k: usize| JointFrame { positions: capture.positions(k), rotations: rotations.then(|| capture.rotations(k)), velocities: None };
        let mut sim = Simulation::new(&capture, &config, frame(0)).unwrap();
        for k in 1..capture.frame_count() {
            sim.step(frame(k)).unwrap();
        }
        let live = sim.metrics(0.0);
        let whole = run(&capture, &config, Record::default()).unwrap().metrics;
        assert!(live.mean_sq_err < 0.01, "rotations {rotations}: {}", live.mean_sq_err);
        assert!(live.mean_sq_err < 20.0 * whole.mean_sq_err + 1e-4, "rotations {rotations}: {} vs {}", live.mean_sq_err, whole.mean_sq_err);
        assert!(live.max_joint_gap_mm.unwrap() < 1.0);
        assert_eq!(sim.reference_points().len(), capture.joint_count());
    }
}

#[test]
fn a_simulation_can_move_to_another_thread() {
    fn assert_send<T: Send>() {}
    assert_send::<Simulation>();
}
