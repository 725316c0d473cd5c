//! Splits a run's wall time into preparation, setup and stepping (diagnostics).
use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{JointFrame, PreparedCapture, SimConfig, Simulation};
use std::time::Instant;

fn main() {
    let file = std::env::args().nth(1).expect("file");
    for _ in 0..3 {
        let t0 = Instant::now();
        let c = Capture::load(&file, CaptureOptions::default()).unwrap();
        let t1 = Instant::now();
        let p = PreparedCapture::new(&c);
        let t2 = Instant::now();
        let frame = |k: usize| JointFrame { positions: p.positions(k), rotations: Some(p.rotations(k)), velocities: None };
        let mut sim = Simulation::new(&p, &SimConfig::default(), frame(0)).unwrap();
        let t3 = Instant::now();
        for k in 1..p.frame_count() {
            sim.step(frame(k)).unwrap();
        }
        let t4 = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        println!(
            "load {:.2} ms, prepare {:.2} ms, new {:.2} ms, step {:.2} ms ({:.1} us/frame, {:.2} substeps)",
            ms(t0, t1),
            ms(t1, t2),
            ms(t2, t3),
            ms(t3, t4),
            ms(t3, t4) * 1e3 / (p.frame_count() - 1) as f64,
            sim.substeps_used() as f64 / (p.frame_count() - 1) as f64
        );
    }
}
