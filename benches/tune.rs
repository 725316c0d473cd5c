//! Simulations per second of the tuner: a Monte Carlo run of 2 points × 9 orders (18
//! simulations) on the bundled paper capture 141_02, with 1 and 2 worker threads, pruned (the
//! default: a candidate stops once it cannot beat the seed) and exhaustive.
//! Criterion's "elements/s" is simulations per second.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mocapsim::bvh::{Capture, CaptureOptions};
use mocapsim::sim::{ControllerKind, PreparedCapture, SimConfig};
use mocapsim::tune::{Control, TuneConfig, tune};
use std::sync::atomic::AtomicBool;

fn simulations_per_second(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/bvh/141_02.bvh");
    let captures = vec![PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).expect("bundled capture"))];
    let base = SimConfig { controller: ControllerKind::Paper, unit_scale: Some(1.0), ..SimConfig::default() };
    let pruned = TuneConfig { base, points: 2, max_order: 19, seed: 1, ..TuneConfig::default() };
    let exhaustive = TuneConfig { prune: false, ..pruned.clone() };
    let stop = AtomicBool::new(false);
    let mut g = c.benchmark_group("tune_141_02");
    g.sample_size(10);
    g.throughput(Throughput::Elements(18));
    for (name, config) in [("monte_carlo", &pruned), ("monte_carlo_exhaustive", &exhaustive)] {
        for threads in [1, 2] {
            g.bench_function(format!("{name}/{threads}_threads"), |b| {
                b.iter(|| tune(&captures, config, threads, &Control { stop: &stop, on_evaluation: &|_| {} }).expect("runs").evaluations.len())
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // criterion's reports draw text through plotters, which needs its font registered.
    config = { mocapsim::plot::register_font(); Criterion::default() };
    targets = simulations_per_second
}
criterion_main!(benches);
