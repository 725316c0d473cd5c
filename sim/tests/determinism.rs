//! The same capture and configuration give bit-identical metrics, run after run and whether
//! the runs happen one after another or on several threads at once.

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{BodyModel, ControllerKind, Metrics, PreparedCapture, Record, SimConfig, run};

fn capture() -> PreparedCapture {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
    PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap())
}

fn bits(m: &Metrics) -> Vec<u64> {
    let mut v = vec![m.mean_sq_err.to_bits(), m.var.to_bits(), m.mpjpe_mm.to_bits(), m.max_joint_gap_mm.unwrap_or(0.0).to_bits()];
    v.extend(m.joints.iter().flat_map(|j| [j.mean_sq_err.to_bits(), j.var.to_bits()]));
    v
}

#[test]
fn repeated_runs_are_bit_identical_on_one_thread_or_many() {
    let capture = capture();
    for (model, controller) in
        [(BodyModel::Constrained, ControllerKind::Pd), (BodyModel::Skeleton, ControllerKind::Paper), (BodyModel::Constrained, ControllerKind::Torque)]
    {
        let config = SimConfig { model, controller, ..SimConfig::default() };
        let first = bits(&run(&capture, &config, Record::default()).unwrap().metrics);
        assert_eq!(first, bits(&run(&capture, &config, Record::default()).unwrap().metrics));
        let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..3).map(|_| s.spawn(|| bits(&run(&capture, &config, Record::default()).unwrap().metrics))).collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        assert!(parallel.iter().all(|p| *p == first), "{model:?} {controller:?}");
    }
}

#[test]
fn progress_rises_from_zero_to_one_and_changes_nothing() {
    let capture = capture();
    let config = SimConfig::default();
    let seen = std::cell::RefCell::new(Vec::new());
    let out = mocapsim_sim::run_with_progress(&capture, &config, Record::default(), &|p| seen.borrow_mut().push(p)).unwrap();
    let seen = seen.into_inner();
    assert_eq!(seen.first(), Some(&0.0));
    assert_eq!(seen.last(), Some(&1.0));
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
    assert!(seen.iter().filter(|p| **p > 0.0 && **p < 1.0).count() >= 40, "{} reports", seen.len());
    assert!(seen.len() <= 103, "{} reports", seen.len());
    assert_eq!(bits(&out.metrics), bits(&run(&capture, &config, Record::default()).unwrap().metrics));
}
