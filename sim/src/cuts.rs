//! Cuts in a capture: frames where joints jump far beyond the capture's own frame-to-frame
//! motion (clips concatenated into one file, a re-export glitch that throws a limb away for a
//! few frames). No body can follow such a jump, and a controller that tries diverges or opens
//! its joints; a run instead puts the bodies back on the target at a cut.
//!
//! A joint's step into frame `k` (its move from `k−1` to `k`) is a jump when it is more than
//! [`JUMP_RATIO`] times the larger of its steps just before and just after, and more than
//! [`MIN_JUMP_HEIGHTS`] of the figure's height. Real motion is smooth at capture rates: fast
//! moves last several frames, so their steps come in runs of similar size. On the shared
//! captures the largest such ratio of a clean file is 2.8 (01_14, with steps of 3 % of the
//! height); the glitches of `salsa_10_daz` and `05_06_leeds_reexport` are 4 to 40.

use crate::prepared::PreparedCapture;
use std::ops::Range;

/// How many times its neighbouring steps a joint's step must be to make a jump.
pub const JUMP_RATIO: f64 = 4.0;

/// The smallest jump, as a fraction of the figure's height (a ratio between tiny steps of a
/// joint standing still is noise, not a cut).
pub const MIN_JUMP_HEIGHTS: f64 = 0.03;

/// The motion frames in `frames` (after the first) that some joint jumps into, in order.
pub fn find_cuts(capture: &PreparedCapture, frames: Range<usize>, figure_height: f64) -> Vec<usize> {
    let min_jump = MIN_JUMP_HEIGHTS * figure_height;
    let step = |k: usize, j: usize| capture.positions(k)[j].distance(capture.positions(k - 1)[j]);
    let joints = capture.joint_count();
    (frames.start + 1..frames.end)
        .filter(|&k| {
            (0..joints).any(|j| {
                let d = step(k, j);
                let before = if k >= frames.start + 2 { step(k - 1, j) } else { 0.0 };
                let after = if k + 1 < frames.end { step(k + 1, j) } else { 0.0 };
                d > min_jump && d > JUMP_RATIO * before.max(after)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use mocapsim_bvh::{Bvh, Capture, CaptureOptions};

    /// A two-joint capture whose root walks 1 unit per frame along x, with `glitch` frames
    /// where the root turns 150° about z, throwing the leg joint about 97 units away.
    fn walk(frames: usize, glitch: &[usize]) -> PreparedCapture {
        let mut text = String::from(
            "HIERARCHY\nROOT hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n \
             JOINT leg\n {\n  OFFSET 0 -50 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -50 0\n  }\n }\n}\n",
        );
        text.push_str(&format!("MOTION\nFrames: {frames}\nFrame Time: 0.0083333\n"));
        for k in 0..frames {
            let turn = if glitch.contains(&k) { 150.0 } else { 0.0 };
            text.push_str(&format!("{k} 100 0 {turn} 0 0 0 0 0\n"));
        }
        let bvh = Bvh::parse(text.as_bytes(), "walk.bvh").unwrap();
        PreparedCapture::new(&Capture::from_bvh(bvh, CaptureOptions::default()))
    }

    #[test]
    fn a_limb_thrown_away_for_two_frames_is_two_cuts_and_smooth_motion_none() {
        let clean = walk(40, &[]);
        let n = clean.frame_count();
        assert_eq!(find_cuts(&clean, 0..n, 100.0), Vec::<usize>::new());
        let glitched = walk(40, &[20, 21]);
        let first = glitched.first_frame;
        assert_eq!(find_cuts(&glitched, 0..glitched.frame_count(), 100.0), vec![20 - first, 22 - first]);
    }

    #[test]
    fn a_run_puts_the_bodies_back_at_each_cut_instead_of_diverging() {
        let glitched = walk(40, &[20, 21]);
        let out = crate::run(&glitched, &crate::SimConfig::default(), crate::Record::default()).unwrap();
        // File frame numbers: the root turns away at 20 and back at 22.
        assert_eq!(out.metrics.cuts, vec![20, 22]);
        assert!(!out.metrics.diverged);
        let clean = crate::run(&walk(40, &[]), &crate::SimConfig::default(), crate::Record::default()).unwrap();
        assert!(clean.metrics.cuts.is_empty());
    }
}
