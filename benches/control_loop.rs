//! The per-frame control loop (targets, forces, physics step, metric update) for the
//! constrained skeleton of a real CMU capture, and a whole-capture simulation.
//!
//! `cargo bench --bench control_loop` prints µs per frame; frames per second of capture
//! simulated is its inverse times the frame time. Compare with the references in
//! `../shared/anchors/` on the same file with `scripts/compare-anchors.sh`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mocapsim::bvh::{Capture, CaptureOptions};
use mocapsim::sim::{ControllerKind, JointFrame, PreparedCapture, Record, SimConfig, Simulation, run};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// 01_01 (2751 frames) when the shared collection is beside the checkout, else the bundled 12_01.
fn capture() -> (String, PreparedCapture) {
    let shared = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/bvh/cmu/01_01.bvh");
    let bundled = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/bvh/12_01.bvh");
    let path = if std::path::Path::new(shared).exists() { shared } else { bundled };
    let c = Capture::load(path, CaptureOptions::default()).expect("a CMU capture");
    (path.rsplit('/').next().unwrap_or(path).to_string(), PreparedCapture::new(&c))
}

fn control_loop(c: &mut Criterion) {
    let (name, capture) = capture();
    let pd = SimConfig::default();
    let torque = SimConfig { controller: ControllerKind::Torque, ..SimConfig::default() };
    let frames = capture.frame_count();
    let frame = |k: usize| JointFrame { positions: capture.positions(k), rotations: Some(capture.rotations(k)), velocities: None };
    let mut g = c.benchmark_group("control_loop");
    g.throughput(Throughput::Elements(1));
    // The `torque` frame beside the `pd` one: the contact problem, the Newton–Euler pass, the
    // link motors and its physics rate of at least 960 Hz (8 substeps a frame here).
    for (law, config) in [("pd", &pd), ("torque", &torque)] {
        let id = if law == "pd" { format!("one_frame/constrained/{name}") } else { format!("one_frame/torque/{name}") };
        g.bench_function(id, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut sim = Simulation::new(&capture, config, frame(0)).expect("valid config");
                let mut k = 1;
                for _ in 0..iters {
                    if k == frames {
                        sim = Simulation::new(&capture, config, frame(0)).expect("valid config");
                        k = 1;
                    }
                    let t = Instant::now();
                    black_box(sim.step(frame(k)).ok());
                    total += t.elapsed();
                    k += 1;
                }
                total
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("whole_capture");
    g.sample_size(10);
    g.throughput(Throughput::Elements(frames as u64 - 1));
    g.bench_function(format!("constrained/{name}"), |b| {
        b.iter(|| black_box(run(&capture, &pd, Record::default()).expect("valid").metrics.mean_sq_err))
    });
    g.bench_function(format!("torque/{name}"), |b| {
        b.iter(|| black_box(run(&capture, &torque, Record::default()).expect("valid").metrics.mean_sq_err))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    // criterion's reports draw text through plotters, which needs its font registered.
    config = { mocapsim::plot::register_font(); Criterion::default() };
    targets = control_loop
}
criterion_main!(benches);
