//! Helpers shared by the glTF export tests: the captures they export, and how they are read.
//!
//! The bundled CMU fixture is always there; the shared collection (`../shared/data/bvh` beside
//! the repository) may not be, and its captures are then skipped with a message, unless
//! `MOCAPSIM_REQUIRE_SHARED` is set (CI sets it), where a missing file is a failure.

#![allow(dead_code)]

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_gltf::GltfOptions;
use std::path::PathBuf;

/// The bundled CMU 141_02 run (Y up, CMU units, a T-pose frame 0).
pub fn cmu_141_02() -> Capture {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bvh/141_02.bvh");
    Capture::load(&path, CaptureOptions::default()).expect("the bundled fixture parses")
}

/// A small Z-up capture from the shared collection (pybvh's test file: 24 joints, four rotation
/// orders, 75 frames), by path under `data/bvh/`.
pub const Z_UP: &str = "other/pybvh_bvh_test1.bvh";

/// Small captures from the shared collection: [`Z_UP`]; iClone CC_Base, whose offsets are Z-up
/// and in centimetres, with zero-length End Sites (its root turns the figure Y-up in the
/// world); and a file whose every joint has position channels.
pub const SHARED: [&str; 3] = [Z_UP, "cmu/variants/002_03_iclone_ccbase.bvh", "other/avatar_Reference_all_joints_6ch.bvh"];

/// A capture from the shared collection, or `None` (after saying so) when it is not there.
pub fn shared(name: &str) -> Option<Capture> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/bvh").join(name);
    if !path.is_file() {
        if std::env::var_os("MOCAPSIM_REQUIRE_SHARED").is_some() {
            panic!("MOCAPSIM_REQUIRE_SHARED is set but {} does not exist", path.display());
        }
        eprintln!("skipping {name}: {} not found (the shared capture collection is not beside this checkout)", path.display());
        return None;
    }
    Some(Capture::load(&path, CaptureOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}")))
}

/// Export options from the bvh crate's guesses (up axis, unit, motion frames).
pub fn options(capture: &Capture) -> GltfOptions {
    GltfOptions::for_capture(capture)
}
