//! Cuts on the shared captures: the two files with jumps (`salsa_10_daz` jumps a limb at frame
//! 357, `05_06_leeds_reexport` has a run of re-export glitches) are found, no clean capture's
//! frame is (every other CMU file and every file of `other/`), and runs go through the cuts. A
//! false cut would reset a run's bodies in the middle of real motion; a missed one lets a run
//! diverge or open its joints on a jump no body can follow.

mod common;
use common::shared;

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::PreparedCapture;
use mocapsim_sim::cuts::find_cuts;
use std::path::PathBuf;

/// The cuts of `path`, in file frame numbers.
fn cuts_of(path: &PathBuf) -> Vec<usize> {
    let capture = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
    let first = capture.first_frame;
    find_cuts(&capture, 0..capture.frame_count(), capture.figure_height()).into_iter().map(|k| k + first).collect()
}

#[test]
fn the_glitched_captures_have_cuts_and_the_clean_ones_none() {
    let Some(cmu) = shared("cmu") else { return };
    let salsa = cuts_of(&cmu.join("variants/salsa_10_daz.bvh"));
    assert!(salsa.contains(&357), "salsa_10_daz's jump at frame 357 (its divergence frame): {salsa:?}");
    let leeds = cuts_of(&cmu.join("variants/05_06_leeds_reexport.bvh"));
    assert!(leeds.len() >= 4, "05_06_leeds_reexport's glitches: {leeds:?}");
    let mut clean: Vec<PathBuf> = std::fs::read_dir(&cmu).unwrap().map(|e| e.unwrap().path()).collect();
    clean.extend(std::fs::read_dir(cmu.join("variants")).unwrap().map(|e| e.unwrap().path()));
    clean.extend(std::fs::read_dir(cmu.join("../other")).unwrap().map(|e| e.unwrap().path()));
    for path in clean.iter().filter(|p| p.extension().is_some_and(|e| e == "bvh")) {
        let name = path.file_stem().unwrap().to_string_lossy();
        if name == "salsa_10_daz" || name == "05_06_leeds_reexport" {
            continue;
        }
        assert_eq!(cuts_of(path), Vec::<usize>::new(), "{name}");
    }
}

/// The two glitched captures simulate with the defaults: the run puts the bodies back at
/// each cut instead of diverging (salsa_10_daz did at frame 357) or tearing its joints
/// (05_06_leeds_reexport opened a 1.6 mm gap), lists the cuts, and holds 1 mm elsewhere.
#[test]
fn runs_put_the_bodies_back_at_cuts_and_hold_their_joints_elsewhere() {
    let Some(cmu) = shared("cmu") else { return };
    for name in ["salsa_10_daz", "05_06_leeds_reexport"] {
        let path = cmu.join("variants").join(format!("{name}.bvh"));
        let capture = PreparedCapture::new(&Capture::load(&path, CaptureOptions::default()).unwrap());
        let out = mocapsim_sim::run(&capture, &mocapsim_sim::SimConfig::default(), mocapsim_sim::Record::default()).unwrap();
        let m = &out.metrics;
        assert!(!m.diverged, "{name} diverged at {:?}", m.diverged_at_frame);
        assert_eq!(m.cuts, cuts_of(&path), "{name}: the run's cuts are the capture's");
        let gap = m.max_joint_gap_mm.unwrap();
        assert!(gap <= 1.0, "{name}: joint gap {gap:.3} mm outside the cuts");
        assert!(m.mpjpe_mm < 5.0, "{name}: {:.2} mm", m.mpjpe_mm);
    }
}

/// A clean capture has no cuts, so its run is what it was without them.
#[test]
fn a_clean_capture_runs_without_cuts() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/bvh/141_02.bvh");
    let capture = PreparedCapture::new(&Capture::load(&path, CaptureOptions::default()).unwrap());
    let out = mocapsim_sim::run(&capture, &mocapsim_sim::SimConfig::default(), mocapsim_sim::Record::default()).unwrap();
    assert!(out.metrics.cuts.is_empty());
}
