//! Parse throughput (MB/s) on a real CMU capture, and forward kinematics over all its frames.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mocapsim::bvh::{Bvh, Kinematics, Pose, PositionChannels};
use std::hint::black_box;

fn capture_bytes() -> Vec<u8> {
    // 12_01 (394 kB, 524 frames) ships with the repo; the shared 01_01 (2 MB) is used when present.
    let shared = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/bvh/cmu/01_01.bvh");
    let bundled = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/bvh/12_01.bvh");
    std::fs::read(shared).or_else(|_| std::fs::read(bundled)).expect("a CMU capture to parse")
}

fn parse(c: &mut Criterion) {
    let bytes = capture_bytes();
    let mut g = c.benchmark_group("parse");
    g.throughput(Throughput::Bytes(bytes.len() as u64));
    g.bench_function("cmu_bvh", |b| b.iter(|| Bvh::parse(black_box(&bytes), "bench").unwrap()));
    g.finish();
    let bvh = Bvh::parse(&bytes, "bench").unwrap();
    let mut g = c.benchmark_group("forward_kinematics");
    g.throughput(Throughput::Elements(bvh.motion.frame_count() as u64));
    g.bench_function("all_frames", |b| {
        let kin = Kinematics::new(&bvh, PositionChannels::Auto);
        let mut pose = Pose::default();
        b.iter(|| {
            for f in 0..bvh.motion.frame_count() {
                kin.pose_into(f, &mut pose);
            }
            black_box(pose.positions[0])
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    // criterion's reports draw text through plotters, which needs its font registered.
    config = { mocapsim::plot::register_font(); Criterion::default() };
    targets = parse
}
criterion_main!(benches);
