//! `run_bounded`'s lower bound is exact at the end of a run: bounded by its own error a run
//! finishes, with the same numbers; bounded a millionth below, it stops at its last frame, with
//! the bound equal to its error. So the bound counts every frame a whole run measures, over
//! the right frame count (the tuner's pruning is only exact if it does).

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{ControllerKind, PreparedCapture, Record, SimConfig, run, run_bounded};

fn capture() -> PreparedCapture {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
    PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap())
}

#[test]
fn the_bound_reaches_the_runs_error_exactly_at_its_last_frame() {
    let c = capture();
    let paper = SimConfig { controller: ControllerKind::Paper, unit_scale: Some(1.0), ..SimConfig::default() };
    for config in [SimConfig::default(), paper.clone(), SimConfig { frames: Some([5, 60]), ..paper }] {
        let whole = run(&c, &config, Record::default()).unwrap();
        let e = whole.metrics.mean_sq_err;
        let last = *whole.frames.last().unwrap();
        let finished = run_bounded(&c, &config, e).unwrap().expect("bounded by its own error, the run finishes");
        assert_eq!(finished.metrics.frames, whole.metrics.frames);
        assert_eq!(finished.metrics.mean_sq_err.to_bits(), e.to_bits());
        let stopped = run_bounded(&c, &config, e * (1.0 - 1e-6)).unwrap().expect_err("a millionth below, it stops");
        assert_eq!(stopped.frame, last, "{config:?}");
        assert!((stopped.lower_bound / e - 1.0).abs() < 1e-12, "{} against {e}", stopped.lower_bound);
    }
}
