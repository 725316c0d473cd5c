//! The ~50 MB CMU-style capture the parser is timed on: a real capture's MOTION lines repeated,
//! with a `Frames:` line that matches, so it parses under the strict frame count.
//!
//! The source is the shared 01_01 (2 MB, 2751 frames) when `../shared` is beside the checkout,
//! else the bundled 12_01. The bytes are also written to `target/bench-data/` so the same file can
//! be given to `mocapsim info` or another parser.

use std::path::{Path, PathBuf};

/// The size the repeated capture grows to, at least.
pub const TARGET_BYTES: usize = 50_000_000;

/// The capture the big file is made of, and its name.
pub fn source_capture() -> (Vec<u8>, &'static str) {
    let shared = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/data/bvh/cmu/01_01.bvh");
    let bundled = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/12_01.bvh");
    match std::fs::read(shared) {
        Ok(bytes) => (bytes, "01_01"),
        Err(_) => (std::fs::read(bundled).expect("the bundled fixtures/bvh/12_01.bvh"), "12_01"),
    }
}

/// Byte offset just past the line that holds `Frame Time:` (where the motion lines begin), and
/// the span of the number after `Frames:`.
fn header_layout(bytes: &[u8]) -> (usize, std::ops::Range<usize>) {
    let find = |needle: &[u8], from: usize| bytes[from..].windows(needle.len()).position(|w| w == needle).map(|p| p + from).expect("a BVH header");
    let frames_key = find(b"Frames:", 0) + b"Frames:".len();
    let start = frames_key + bytes[frames_key..].iter().take_while(|b| b.is_ascii_whitespace()).count();
    let end = start + bytes[start..].iter().take_while(|b| b.is_ascii_digit()).count();
    let time = find(b"Frame Time:", end);
    let line_end = time + bytes[time..].iter().position(|&b| b == b'\n').expect("a line after `Frame Time:`") + 1;
    (line_end, start..end)
}

/// `source`'s motion lines repeated until the text is at least `target` bytes long, with
/// `Frames:` set to the number of lines written.
pub fn repeat_motion(source: &[u8], target: usize) -> Vec<u8> {
    let (motion_start, frames_span) = header_layout(source);
    let mut motion = &source[motion_start..];
    while motion.last().is_some_and(|b| b.is_ascii_whitespace()) {
        motion = &motion[..motion.len() - 1];
    }
    let line_break: &[u8] = if source[..motion_start].ends_with(b"\r\n") { b"\r\n" } else { b"\n" };
    let lines_per_copy = motion.iter().filter(|&&b| b == b'\n').count() + 1;
    let copies = target.div_ceil(motion.len() + line_break.len()).max(1);
    let mut out = Vec::with_capacity(motion_start + copies * (motion.len() + line_break.len()) + 16);
    out.extend_from_slice(&source[..frames_span.start]);
    out.extend_from_slice((copies * lines_per_copy).to_string().as_bytes());
    out.extend_from_slice(&source[frames_span.end..motion_start]);
    for _ in 0..copies {
        out.extend_from_slice(motion);
        out.extend_from_slice(line_break);
    }
    out
}

/// The target folder this bench binary was built into (`target/release/deps/<bench>` → `target`).
fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the bench's own path");
    exe.ancestors().nth(3).map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("target"))
}

/// The ~50 MB capture's bytes; also written (atomically) to `target/bench-data/cmu_50mb.bvh`.
pub fn big_capture() -> (Vec<u8>, PathBuf) {
    let (source, name) = source_capture();
    let bytes = repeat_motion(&source, TARGET_BYTES);
    let dir = target_dir().join("bench-data");
    std::fs::create_dir_all(&dir).expect("a bench-data folder in the target folder");
    let path = dir.join("cmu_50mb.bvh");
    let unchanged = std::fs::read(&path).is_ok_and(|old| old == bytes);
    if !unchanged {
        mocapsim_output::write_bytes(&path, mocapsim_output::Overwrite::Allow, &[], &bytes).expect("writable bench-data");
    }
    eprintln!("{}: {} bytes, {name}'s motion repeated", path.display(), bytes.len());
    (bytes, path)
}
