//! Helpers shared by the sim crate's integration tests.

use mocapsim_bvh::{Bvh, Kinematics, PositionChannels};
use std::path::PathBuf;

/// A file or folder of the shared collection (`../shared/data/bvh/REL`), or `None` (after
/// saying so) when it is not beside the checkout; `MOCAPSIM_REQUIRE_SHARED=1` makes its absence
/// a failure.
#[allow(dead_code)] // Not every test binary that shares this module reads the collection.
pub fn shared(rel: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/bvh").join(rel);
    if p.exists() {
        return Some(p);
    }
    assert!(std::env::var_os("MOCAPSIM_REQUIRE_SHARED").is_none(), "{} is missing", p.display());
    eprintln!("skipping: {} not found", p.display());
    None
}

/// How far the joints of `bvh` (read under `auto`) are from the run's positions at worst (file
/// units): an export's distance from the run it was written from.
#[allow(dead_code)] // Not every test binary that shares this module exports.
pub fn farthest_from_the_run(bvh: &Bvh, out: &mocapsim_sim::RunOutput) -> f64 {
    let kin = Kinematics::new(bvh, PositionChannels::Auto);
    let joints: Vec<usize> = bvh.skeleton.joint_indices().collect();
    let mut worst: f64 = 0.0;
    for (k, &frame) in out.frames.iter().enumerate() {
        let pose = kin.pose(frame);
        for (j, &e) in joints.iter().enumerate() {
            worst = worst.max(pose.positions[e].distance(out.positions[k][j]));
        }
    }
    worst
}
