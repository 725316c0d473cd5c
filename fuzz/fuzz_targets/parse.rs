//! Feeds arbitrary bytes to the BVH parser. Any panic is a bug. When the input parses, the
//! written form must parse back to the same file: an identical hierarchy (`==` on the
//! skeleton) and bit-identical frame time and motion values.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mocapsim_bvh::{parse, ParseOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(bvh) = parse(data, "fuzz.bvh", ParseOptions::default()) else {
        return;
    };
    let written = bvh.to_bvh_string();
    let again = match parse(written.as_bytes(), "rewritten.bvh", ParseOptions::default()) {
        Ok(b) => b,
        Err(e) => panic!("written BVH does not parse back: {e}\n--- written ---\n{written}"),
    };
    assert!(again.skeleton == bvh.skeleton, "hierarchy changed in the round trip\n--- written ---\n{written}");
    assert_eq!(
        again.motion.frame_time().to_bits(),
        bvh.motion.frame_time().to_bits(),
        "frame time changed in the round trip ({} -> {})",
        bvh.motion.frame_time(),
        again.motion.frame_time()
    );
    assert_eq!(again.motion.channels(), bvh.motion.channels(), "channel count changed in the round trip");
    assert_eq!(again.motion.frame_count(), bvh.motion.frame_count(), "frame count changed in the round trip");
    let (a, b) = (bvh.motion.values(), again.motion.values());
    assert_eq!(a.len(), b.len(), "number of motion values changed in the round trip");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "motion value {i} changed in the round trip ({x:?} -> {y:?})");
    }
});
