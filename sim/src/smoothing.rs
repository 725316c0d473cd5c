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
    /// Smooths `capture` with a Gaussian of `sigma_seconds`; the window shrinks near the ends
    /// (renormalised), so the first and last frames stay close to the capture's.
    pub fn new(capture: &PreparedCapture, sigma_seconds: f64) -> SmoothedMotion {
        let joints = capture.joint_count();
        let frames = capture.frame_count();
        let sigma = sigma_seconds / capture.frame_time;
        let w = kernel(sigma.max(1e-9), frames);
        let r = w.len() / 2;
        let mut positions = Vec::with_capacity(frames * joints);
        let mut rotations = Vec::with_capacity(frames * joints);
        for k in 0..frames {
            let lo = k.saturating_sub(r);
            let hi = (k + r).min(frames - 1);
            for j in 0..joints {
                let centre = capture.rotations(k)[j];
                let (mut p, mut q, mut total) = (DVec3::ZERO, DVec4::ZERO, 0.0);
                for i in lo..=hi {
                    let weight = w[i + r - k];
                    p += capture.positions(i)[j] * weight;
                    let qi = DVec4::from(capture.rotations(i)[j]);
                    q += if qi.dot(DVec4::from(centre)) < 0.0 { -qi } else { qi } * weight;
                    total += weight;
                }
                positions.push(p / total);
                rotations.push(DQuat::from_vec4(q).normalize());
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

#[cfg(test)]
mod tests {
    use super::*;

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
