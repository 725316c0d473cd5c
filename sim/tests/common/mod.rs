//! Helpers shared by the sim crate's integration tests.

use std::path::PathBuf;

/// A file or folder of the shared collection (`../shared/data/bvh/REL`), or `None` (after
/// saying so) when it is not beside the checkout; `MOCAPSIM_REQUIRE_SHARED=1` makes its absence
/// a failure.
pub fn shared(rel: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/bvh").join(rel);
    if p.exists() {
        return Some(p);
    }
    assert!(std::env::var_os("MOCAPSIM_REQUIRE_SHARED").is_none(), "{} is missing", p.display());
    eprintln!("skipping: {} not found", p.display());
    None
}
