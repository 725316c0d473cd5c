//! The paper's law on one free body, against its closed form. Rapier keeps user forces until
//! they are reset; this scene fails if a frame's force leaks into the next (the velocity would
//! run away) or if less or more than one frame's force is applied.

use mocapsim_bvh::{Bvh, Capture, CaptureOptions, TPosePolicy};
use mocapsim_sim::{BodyModel, ControllerKind, PreparedCapture, Record, SimConfig, run};

/// A one-joint capture moving along x as `x(t)`, sampled every `dt`.
fn one_body(frames: usize, dt: f64, x: impl Fn(f64) -> f64) -> PreparedCapture {
    let mut text =
        String::from("HIERARCHY\nROOT Ball\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\n");
    text += &format!("Frames: {frames}\nFrame Time: {dt}\n");
    for f in 0..frames {
        text += &format!("{} 1 0\n", x(f as f64 * dt));
    }
    let bvh = Bvh::parse(text.as_bytes(), "one_body").unwrap();
    PreparedCapture::new(&Capture::from_bvh(bvh, CaptureOptions { tpose: TPosePolicy::Keep, ..CaptureOptions::default() }))
}

fn paper(kf: f64, gravity: f64) -> SimConfig {
    SimConfig {
        model: BodyModel::Independent,
        controller: ControllerKind::Paper,
        kf: Some(kf),
        kvc: Some(1.0),
        order: Some(3),
        unit_scale: Some(1.0),
        gravity,
        ground: false,
        substeps: Some(1),
        ..SimConfig::default()
    }
}

fn velocities(out: &mocapsim_sim::RunOutput) -> Vec<f64> {
    out.momenta.iter().map(|m| f64::from(m[0].0.x)).collect()
}

#[test]
fn one_frame_of_force_per_frame_matches_the_closed_form() {
    let (dt, kf) = (1.0 / 120.0, 24.0);
    // Constant acceleration: the target velocity ramps, v*(t) = 2t (x = t²).
    let capture = one_body(60, dt, |t| t * t);
    let out = run(&capture, &paper(kf, 0.0), Record { momenta: true, ..Record::default() }).unwrap();
    let v = velocities(&out);
    // v(f+1) = v(f) + dt·Kf·(v*(f+1) − v(f)), with v* the 3-point central difference
    // (one-sided at the ends) and v(0) = v*(0).
    let x = |f: usize| (f as f64 * dt).powi(2);
    let target = |f: usize| match f {
        0 => (x(1) - x(0)) / dt,
        59 => (x(59) - x(58)) / dt,
        f => (x(f + 1) - x(f - 1)) / (2.0 * dt),
    };
    // One momentum per frame, the initial pose included: an empty record would pass the loop.
    assert_eq!(v.len(), 60);
    let mut expected = target(0);
    for (f, &got) in v.iter().enumerate() {
        if f > 0 {
            expected += dt * kf * (target(f) - expected);
        }
        assert!((got - expected).abs() < 1e-4 * (1.0 + expected.abs()), "frame {f}: {got} vs {expected}");
    }
}

#[test]
fn under_gravity_the_paper_law_lags_by_g_over_kf() {
    let (dt, kf, g) = (1.0 / 120.0, 20.0, 9.81);
    let capture = one_body(600, dt, |_| 0.0);
    let out = run(&capture, &paper(kf, g), Record { momenta: true, ..Record::default() }).unwrap();
    // Up is +y here: the body settles into falling at g/Kf while its target stands still.
    let vy = f64::from(out.momenta.last().unwrap()[0].0.y);
    assert!((vy + g / kf).abs() < 1e-3, "{vy} vs {}", -g / kf);
}
