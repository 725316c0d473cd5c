//! Zero-phase Gaussian smoothing of a capture's joint paths, for the `torque` controller's
//! feed-forward: its accelerations come from second differences, which turn a millimetre of
//! capture jitter at 120 fps into 3 g.

use crate::prepared::PreparedCapture;
use glam::{DQuat, DVec3, DVec4};

/// Joint positions and orientations of every motion frame, smoothed over frames.
#[derive(Debug, Clone)]
pub struct SmoothedMotion {
    joints: usize,
    positions: Vec<DVec3>,
    rotations: Vec<DQuat>,
}

/// Normalised Gaussian weights for offsets `-r..=r` frames, standard deviation `sigma` frames,
/// `r` three deviations but at most `max_radius` (a window wider than the capture reaches no
/// further frame; the `simulate` fuzz target found a huge smoothing overflowing the allocation).
fn kernel(sigma: f64, max_radius: usize) -> Vec<f64> {
    let r = (3.0 * sigma).ceil().min(max_radius as f64) as usize;
    let w: Vec<f64> = (0..=2 * r).map(|i| (-((i as f64 - r as f64).powi(2)) / (2.0 * sigma * sigma)).exp()).collect();
    let s: f64 = w.iter().sum();
    w.iter().map(|v| v / s).collect()
}

impl SmoothedMotion {
    /// Smooths `capture` with a Gaussian of `sigma_seconds`. Beyond its ends each path is
    /// continued by point reflection about the end frame (`2·x₀ − xᵢ`, and `q₀·qᵢ⁻¹·q₀` for an
    /// orientation): the "odd" padding of signal processing, so a steady motion keeps its speed
    /// and place right up to the first and last frames. A window that only shrank there would
    /// put the first frame ahead of the capture (by about 0.8 σ of travel, 2 cm on a CMU walk)
    /// and start the figure nearly still, 4 cm behind after ten frames, which the torque law
    /// then had to catch up in a lunge.
    ///
    /// `cuts` (motion frames where the capture jumps, see [`crate::cuts`], ascending) end one
    /// stretch and start the next: each is smoothed on its own, with its own ends, so no frame
    /// is averaged with one across a jump.
    pub fn new(capture: &PreparedCapture, sigma_seconds: f64, cuts: &[usize]) -> SmoothedMotion {
        let joints = capture.joint_count();
        let frames = capture.frame_count();
        let sigma = sigma_seconds / capture.frame_time;
        let mut positions = Vec::with_capacity(frames * joints);
        let mut rotations = Vec::with_capacity(frames * joints);
        let bounds: Vec<usize> =
            std::iter::once(0).chain(cuts.iter().copied().filter(|&c| c > 0 && c < frames)).chain(std::iter::once(frames)).collect();
        for stretch in bounds.windows(2).filter(|b| b[0] < b[1]) {
            let (first, last) = (stretch[0], stretch[1] - 1);
            // A reflected frame must exist: at most the stretch's length each side.
            let w = kernel(sigma.max(1e-9), last - first);
            let r = (w.len() / 2) as isize;
            for k in first..=last {
                for j in 0..joints {
                    let centre = capture.rotations(k)[j];
                    let (mut p, mut q) = (DVec3::ZERO, DVec4::ZERO);
                    for (o, weight) in (-r..=r).zip(&w) {
                        let (pi, qi) = reflected(capture, j, k as isize + o, first, last);
                        p += pi * *weight;
                        let qi = DVec4::from(qi);
                        q += if qi.dot(DVec4::from(centre)) < 0.0 { -qi } else { qi } * *weight;
                    }
                    positions.push(p);
                    rotations.push(DQuat::from_vec4(q).normalize());
                }
            }
        }
        SmoothedMotion { joints, positions, rotations }
    }

    /// Joint positions at motion frame `k`.
    pub fn positions(&self, k: usize) -> &[DVec3] {
        &self.positions[k * self.joints..(k + 1) * self.joints]
    }

    /// Joint orientations at motion frame `k`.
    pub fn rotations(&self, k: usize) -> &[DQuat] {
        &self.rotations[k * self.joints..(k + 1) * self.joints]
    }
}

/// Joint `j`'s position and orientation at frame `i` of the stretch `first..=last`; `i` may lie
/// up to the stretch's length before or after it: there, the point reflection of the frame as
/// far inside about the end frame.
fn reflected(capture: &PreparedCapture, j: usize, i: isize, first: usize, last: usize) -> (DVec3, DQuat) {
    let at = |k: usize| (capture.positions(k)[j], capture.rotations(k)[j]);
    let mirror = |end: usize, inside: usize| {
        let ((p0, q0), (pi, qi)) = (at(end), at(inside));
        (2.0 * p0 - pi, (q0 * qi.inverse() * q0).normalize())
    };
    let first_i = first as isize;
    if i < first_i {
        mirror(first, (2 * first_i - i) as usize)
    } else if i as usize > last {
        mirror(last, 2 * last - i as usize)
    } else {
        at(i as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mocapsim_bvh::{Bvh, Capture, CaptureOptions};

    /// A two-joint capture walking 1.3 units per frame along x while its root turns 2° per
    /// frame about y and its leg swings on a sine, over `frames` frames.
    fn steady_walk(frames: usize) -> PreparedCapture {
        walk_with_jump(frames, usize::MAX)
    }

    /// [`steady_walk`], its root jumping 200 units along z from frame `jump` on.
    fn walk_with_jump(frames: usize, jump: usize) -> PreparedCapture {
        let mut text = String::from(
            "HIERARCHY\nROOT hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n \
             JOINT leg\n {\n  OFFSET 0 -50 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -50 0\n  }\n }\n}\n",
        );
        text.push_str(&format!("MOTION\nFrames: {frames}\nFrame Time: 0.0083333\n"));
        for k in 0..frames {
            let swing = 20.0 * (k as f64 * 0.2).sin();
            let z = if k >= jump { 200.0 } else { 0.0 };
            text.push_str(&format!("{} 100 {z} 0 0 {} {swing} 0 0\n", 1.3 * k as f64, 2.0 * k as f64));
        }
        let bvh = Bvh::parse(text.as_bytes(), "walk.bvh").unwrap();
        PreparedCapture::new(&Capture::from_bvh(bvh, CaptureOptions::default()))
    }

    #[test]
    fn a_steady_motion_keeps_its_place_and_speed_up_to_the_ends() {
        let capture = steady_walk(40);
        let smoothed = SmoothedMotion::new(&capture, 4.0 * capture.frame_time, &[]);
        let last = capture.frame_count() - 1;
        for k in [0, 1, 5, last - 1, last] {
            // The root moves and turns at a constant rate: smoothing leaves it where it is,
            // end frames included (a shrinking window put frame 0 about 4 units ahead).
            let (p, q) = (smoothed.positions(k)[0], smoothed.rotations(k)[0]);
            assert!((p - capture.positions(k)[0]).length() < 1e-9, "frame {k}: {p} against {}", capture.positions(k)[0]);
            let turn = q.angle_between(capture.rotations(k)[0]);
            assert!(turn < 1e-6, "frame {k}: {turn} rad");
        }
        // The leg's swing (a sine) is smoothed, but its end frames stay on the capture's.
        for k in [0, last] {
            assert!(smoothed.rotations(k)[1].angle_between(capture.rotations(k)[1]) < 1e-6, "frame {k}");
        }
        let mid = capture.frame_count() / 2;
        assert!(smoothed.rotations(mid)[1].angle_between(capture.rotations(mid)[1]) > 1e-3, "the swing should be smoothed");
    }

    #[test]
    fn a_cut_ends_one_stretch_and_starts_the_next() {
        let capture = walk_with_jump(40, 20);
        let sigma = 4.0 * capture.frame_time;
        let split = SmoothedMotion::new(&capture, sigma, &[20]);
        for k in 16..24 {
            let off = (split.positions(k)[0] - capture.positions(k)[0]).length();
            assert!(off < 1e-9, "frame {k}: {off} units off");
        }
        // Smoothed across the jump, the frames beside it are pulled tens of units towards it.
        let across = SmoothedMotion::new(&capture, sigma, &[]);
        assert!((across.positions(19)[0] - capture.positions(19)[0]).length() > 10.0);
        // Tiny stretches and captures smooth to themselves.
        let short = walk_with_jump(2, 1);
        let s = SmoothedMotion::new(&short, sigma, &[1]);
        assert_eq!((s.positions(0)[0], s.positions(1)[0]), (short.positions(0)[0], short.positions(1)[0]));
    }

    #[test]
    fn the_kernel_is_normalised_and_symmetric() {
        let w = kernel(2.0, 100);
        assert_eq!(w.len(), 13);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!((w[0] - w[12]).abs() < 1e-15 && w[6] > w[5]);
    }

    #[test]
    fn a_smoothing_wider_than_the_capture_reaches_only_its_frames() {
        // A day of smoothing at 120 fps: three deviations would be 3·10⁷ frames each side.
        let w = kernel(86_400.0 * 120.0, 8);
        assert_eq!(w.len(), 17);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}
