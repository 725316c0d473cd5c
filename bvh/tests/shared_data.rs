//! Locating the shared capture collection (`../shared/data/bvh` beside the repository).
//!
//! When it is absent (a fresh clone on its own) the tests that need it say so and pass; set
//! `MOCAPSIM_REQUIRE_SHARED=1` (CI does) to make its absence a failure.

use std::path::PathBuf;

/// The shared BVH folder, or `None` (after printing why) when it is not there.
pub fn shared_bvh_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/bvh");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var_os("MOCAPSIM_REQUIRE_SHARED").is_some() {
        panic!("MOCAPSIM_REQUIRE_SHARED is set but {} does not exist", dir.display());
    }
    eprintln!("skipping: {} not found (the shared capture collection is not beside this checkout)", dir.display());
    None
}

/// Every `.bvh` file under `dir`, recursively, sorted.
pub fn bvh_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("readable folder") {
            let path = entry.expect("readable entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("bvh")) {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}
