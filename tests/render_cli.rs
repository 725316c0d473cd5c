//! End to end: `mocapsim render` simulates a real capture and draws stills of two frames.
//!
//! Needs a graphics adapter (a GPU, or Mesa's lavapipe: `apt-get install mesa-vulkan-drivers`).
//! Without any adapter at all the test prints why and passes, unless
//! `MOCAPSIM_REQUIRE_GPU_ADAPTER=1` is set (as CI does), when it fails.
#![cfg(feature = "viewer")]

use image::{Rgba, RgbaImage};
use std::path::Path;
use std::process::{Command, Output};

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/bvh/141_02.bvh");
const PANEL: (u32, u32) = (320, 240);

fn mocapsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mocapsim")).args(args).output().expect("run mocapsim")
}

/// True (after printing why) when the command failed only because no adapter exists and the
/// environment does not require one.
fn skipped_for_no_adapter(out: &Output) -> bool {
    let stderr = String::from_utf8_lossy(&out.stderr);
    if out.status.success() || !stderr.contains("no graphics adapter was found") {
        return false;
    }
    if std::env::var("MOCAPSIM_REQUIRE_GPU_ADAPTER").is_ok_and(|v| v == "1") {
        panic!("MOCAPSIM_REQUIRE_GPU_ADAPTER=1 but there is no graphics adapter:\n{stderr}");
    }
    println!("SKIPPED: no graphics adapter at all (install mesa-vulkan-drivers to run this test):\n{stderr}");
    true
}

/// Translucent blue ghost (see the viewer's palette).
fn is_ghost(p: &Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    b > r + 60 && b > g + 20
}

/// Opaque orange simulated bodies.
fn is_body(p: &Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    r > g + 40 && g > b && r > b + 70
}

fn count(img: &RgbaImage, x0: u32, f: fn(&Rgba<u8>) -> bool) -> usize {
    (0..PANEL.1).flat_map(|y| (x0..x0 + PANEL.0).map(move |x| (x, y))).filter(|&(x, y)| f(img.get_pixel(x, y))).count()
}

fn render(out: &Path, frames: &str, extra: &[&str]) -> Output {
    let size = format!("{}x{}", PANEL.0, PANEL.1);
    let path = out.to_str().expect("utf-8 temp path");
    let mut args = vec!["render", FIXTURE, "--frames", frames, "--out", path, "--size", &size];
    args.extend_from_slice(extra);
    mocapsim(&args)
}

#[test]
fn two_frames_give_two_different_panels_with_ghost_and_bodies() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("stills.png");
    let out = render(&path, "20,80", &[]);
    if skipped_for_no_adapter(&out) {
        return;
    }
    assert!(out.status.success(), "render failed: {}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&path).expect("a readable PNG").to_rgba8();
    assert_eq!(img.dimensions(), (PANEL.0 * 2, PANEL.1), "two panels side by side");

    let mut colours: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    // Measured on lavapipe: 5222 colours, ~450 ghost and ~1300 body pixels per panel, 40 000
    // pixels differing between the panels; the bounds are a third or less of that, so only a
    // layer that is missing (0) or mostly hidden fails.
    assert!(colours.len() > 100, "image looks blank: {} colours", colours.len());
    for (panel, x0) in [(0, 0), (1, PANEL.0)] {
        let ghost = count(&img, x0, is_ghost);
        let body = count(&img, x0, is_body);
        assert!(ghost > 150, "panel {panel}: too few ghost pixels ({ghost})");
        assert!(body > 300, "panel {panel}: too few body pixels ({body})");
    }
    let differing =
        (0..PANEL.1).flat_map(|y| (0..PANEL.0).map(move |x| (x, y))).filter(|&(x, y)| img.get_pixel(x, y) != img.get_pixel(x + PANEL.0, y)).count();
    assert!(differing > 1000, "panels nearly identical: {differing} pixels differ");

    // The output is not replaced without --force.
    let again = render(&path, "20", &[]);
    assert!(!again.status.success(), "overwrote without --force");
    assert!(String::from_utf8_lossy(&again.stderr).contains("already exists"));
    let forced = render(&path, "20", &["--force"]);
    assert!(forced.status.success(), "{}", String::from_utf8_lossy(&forced.stderr));
    let single = image::open(&path).expect("PNG").to_rgba8();
    assert_eq!(single.dimensions(), PANEL, "one frame gives one panel");
}

#[test]
fn frames_outside_the_capture_are_bad_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("stills.png");
    for frames in ["20,100000", "0", "abc"] {
        let out = render(&path, frames, &[]);
        assert_eq!(out.status.code(), Some(2), "--frames {frames}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(!path.exists(), "--frames {frames} wrote a file");
    }
    let out = render(&path, "100000", &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("frame 100000") && stderr.contains("motion frames"), "{stderr}");
}
