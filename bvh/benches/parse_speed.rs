//! Parse throughput against the `bvh_anim` crate on the same bytes, one after the other in one
//! run so both see the same machine load: the ~50 MB CMU-style capture (see `big_capture.rs`)
//! and the real capture it is made of.
//!
//! `cargo bench -p mocapsim-bvh --bench parse_speed`; `scripts/parse-speed.sh ROUNDS` repeats the
//! 50 MB pair and prints the medians and their ratio.

mod big_capture;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use mocapsim_bvh::Bvh;
use std::hint::black_box;
use std::time::Duration;

/// Times our parser and `bvh_anim` on `bytes`, ours first.
fn pair(g: &mut BenchmarkGroup<'_, WallTime>, bytes: &[u8]) {
    g.throughput(Throughput::Bytes(bytes.len() as u64));
    g.bench_function("mocapsim", |b| b.iter(|| Bvh::parse(black_box(bytes), "bench").unwrap()));
    g.bench_function("bvh_anim", |b| b.iter(|| bvh_anim::from_bytes(black_box(bytes)).unwrap()));
}

fn parse_speed(c: &mut Criterion) {
    let (big, _path) = big_capture::big_capture();
    let ours = Bvh::parse(&big, "big").unwrap();
    let theirs = bvh_anim::from_bytes(&big).unwrap();
    assert_eq!(ours.motion.frame_count(), theirs.frames().len(), "both parsers read every frame");
    let mut g = c.benchmark_group("parse_50mb");
    // One parse takes a few hundred ms: ten samples of one iteration each.
    g.sample_size(10).measurement_time(Duration::from_secs(8)).warm_up_time(Duration::from_secs(2));
    pair(&mut g, &big);
    g.finish();

    let (real, name) = big_capture::source_capture();
    let mut g = c.benchmark_group(format!("parse_{name}"));
    pair(&mut g, &real);
    g.finish();
}

criterion_group! {
    name = benches;
    // No plots: they need a font registered (the root benches do it through mocapsim-plot).
    config = Criterion::default().without_plots();
    targets = parse_speed
}
criterion_main!(benches);
