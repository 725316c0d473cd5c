//! Error metrics (paper, Eq. 4 and Algorithm 2): per joint, the mean and variance of the squared
//! distance between the capture's joint and its body's reference point, by Welford's method;
//! then averages over joints; plus the worst joint and frame, the error's growth over time and
//! the largest gap between linked bodies.

use crate::physics_metrics::{ContactMetrics, ExternalWrench, Plausibility};
use crate::welford::Welford;
use serde::{Deserialize, Serialize};

/// One joint's error statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointMetrics {
    /// Joint name.
    pub name: String,
    /// Mean squared error over frames (BVH units²), ē²ρ(j).
    pub mean_sq_err: f64,
    /// Variance of the squared error over frames, σ²ρ(j).
    pub var: f64,
    /// Mean position error, millimetres.
    pub mpjpe_mm: f64,
    /// Largest squared error (BVH units²).
    pub max_sq_err: f64,
    /// RMS over frames of the torque the links at this joint applied (N·m in metres; `null`
    /// when the controller applies no joint torques or no link sits at the joint).
    #[serde(default)]
    pub torque_rms_nm: Option<f64>,
    /// Largest torque a link at this joint applied.
    #[serde(default)]
    pub torque_peak_nm: Option<f64>,
    /// Frames where a link at this joint was cut to its torque limit.
    #[serde(default)]
    pub torque_limited_frames: usize,
}

/// The worst single error of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// Joint name.
    pub joint: String,
    /// File frame number.
    pub frame: usize,
    /// Squared error (BVH units²).
    pub sq_err: f64,
}

/// How the error evolves over the capture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Growth {
    /// Least-squares slope of the per-frame mean squared error against time (BVH units²/s).
    pub slope_per_s: f64,
    /// Mean squared error over the first third of the frames (BVH units²).
    pub first_third: f64,
    /// Mean squared error over the last third of the frames (BVH units²).
    pub last_third: f64,
    /// Median of the per-frame mean squared error over the first third (robust to a capture's
    /// glitches; BVH units²).
    pub first_third_median: f64,
    /// The same over the last third.
    pub last_third_median: f64,
}

/// The metrics of a run. Serialized as the `--metrics` JSON (documented in the README).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// ē²ρ of Eq. 4: the mean over joints of each joint's mean squared error (BVH units²).
    pub mean_sq_err: f64,
    /// σ²ρ: the mean over joints of each joint's variance (BVH units⁴).
    pub var: f64,
    /// Mean per-joint position error over all frames and joints, millimetres.
    pub mpjpe_mm: f64,
    /// Largest distance between the two anchors of any link over the run, millimetres
    /// (`null` for models without links).
    pub max_joint_gap_mm: Option<f64>,
    /// True when the run stopped because bodies flew apart or values became non-finite.
    pub diverged: bool,
    /// File frame number where divergence was detected.
    pub diverged_at_frame: Option<usize>,
    /// The first file frame where the root was more than 0.5 m from its target (`null` when it
    /// never was). Under `torque` the figure fell and the run stopped there; `pd` and `paper`
    /// runs go on (their bodies are held up, so it is a tracking lag).
    #[serde(default)]
    pub fell_at_frame: Option<usize>,
    /// File frames of the capture's cuts (joints jumping far beyond its own motion, see
    /// [`crate::cuts`]), where the bodies were put back on the target; their link gaps are
    /// left out of `max_joint_gap_mm`.
    #[serde(default)]
    pub cuts: Vec<usize>,
    /// The external force and torque the controller applied ("hand of god"): every body's
    /// for `pd` and `paper`, the root's residual for `torque`.
    #[serde(default)]
    pub external_wrench: ExternalWrench,
    /// What the ground carried.
    #[serde(default)]
    pub contact: ContactMetrics,
    /// Penetration, floating and foot skating of the simulation and of the capture against the
    /// run's floor (`null` without a ground).
    #[serde(default)]
    pub plausibility: Option<Plausibility>,
    /// Number of frames the error was measured on (every simulated frame after the first).
    pub frames: usize,
    /// Wall-clock seconds of the whole run.
    pub wall_seconds: f64,
    /// Worst joint and frame.
    pub worst: Option<Worst>,
    /// The error's growth over the capture.
    pub growth: Growth,
    /// Per joint.
    pub joints: Vec<JointMetrics>,
}

/// Accumulates errors frame by frame.
#[derive(Debug, Clone)]
pub struct ErrorTracker {
    joints: Vec<Welford>,
    abs_sum: Vec<f64>,
    max_sq: Vec<f64>,
    per_frame: Vec<f64>,
    /// The sum of `per_frame`, kept as frames come (see [`ErrorTracker::summed_frame_means`]).
    per_frame_sum: f64,
    worst: Option<(f64, usize, usize)>,
    max_gap: f64,
    mm_per_unit: f64,
    /// The first joint that counts in the means over joints and the worst.
    first_counted: usize,
}

impl ErrorTracker {
    /// A tracker for `joints` joints; `mm_per_unit` converts BVH units to millimetres.
    pub fn new(joints: usize, mm_per_unit: f64) -> Self {
        ErrorTracker {
            joints: vec![Welford::default(); joints],
            abs_sum: vec![0.0; joints],
            max_sq: vec![0.0; joints],
            per_frame: Vec::new(),
            per_frame_sum: 0.0,
            worst: None,
            max_gap: 0.0,
            mm_per_unit,
            first_counted: 0,
        }
    }

    /// Counts only joints `first..` in the means over joints, the per-frame mean and the worst
    /// (the figure's joints, [`crate::mover_root::FigureJoints`]: a ground-level mover root
    /// stands apart); the joints before keep their own statistics.
    pub fn counting_from(mut self, first: usize) -> Self {
        self.first_counted = first;
        self
    }

    /// Adds one frame of squared errors (BVH units², one per joint) at file frame `frame`.
    pub fn push_frame(&mut self, frame: usize, sq_errors: &[f64]) {
        let (mut sum, mut count) = (0.0, 0usize);
        for (j, &e2) in sq_errors.iter().enumerate() {
            self.joints[j].push(e2);
            self.abs_sum[j] += e2.sqrt();
            self.max_sq[j] = self.max_sq[j].max(e2);
            if j < self.first_counted {
                continue;
            }
            sum += e2;
            count += 1;
            if self.worst.is_none_or(|(w, _, _)| e2 > w) {
                self.worst = Some((e2, j, frame));
            }
        }
        let frame_mean = sum / count.max(1) as f64;
        self.per_frame.push(frame_mean);
        self.per_frame_sum += frame_mean;
    }

    /// The last frame's mean squared error over the counted joints (0 before any frame).
    pub fn last_frame_mean(&self) -> f64 {
        self.per_frame.last().copied().unwrap_or(0.0)
    }

    /// The sum over the frames so far of each frame's mean squared error over the counted
    /// joints. Every term is at least 0, so once a run of `frames` frames has this much, its
    /// ē²ρ will be at least `summed_frame_means() / frames`: a lower bound that only grows.
    pub fn summed_frame_means(&self) -> f64 {
        self.per_frame_sum
    }

    /// Records a link gap (BVH units).
    pub fn push_gap(&mut self, gap_units: f64) {
        self.max_gap = self.max_gap.max(gap_units);
    }

    /// Frames recorded so far.
    pub fn frames(&self) -> usize {
        self.per_frame.len()
    }

    /// Mean squared error over joints of the frames so far (ē²ρ).
    pub fn mean_sq_err(&self) -> f64 {
        mean(self.joints.iter().skip(self.first_counted).map(Welford::mean))
    }

    /// The finished metrics. `dt` is the frame time, `names` the joint names.
    pub fn finish(&self, names: &[String], dt: f64, has_links: bool, diverged_at: Option<usize>, wall_seconds: f64) -> Metrics {
        let n = self.frames().max(1) as f64;
        let joints: Vec<JointMetrics> = names
            .iter()
            .enumerate()
            .map(|(j, name)| JointMetrics {
                name: name.clone(),
                mean_sq_err: self.joints[j].mean(),
                var: self.joints[j].variance(),
                mpjpe_mm: self.abs_sum[j] / n * self.mm_per_unit,
                max_sq_err: self.max_sq[j],
                torque_rms_nm: None,
                torque_peak_nm: None,
                torque_limited_frames: 0,
            })
            .collect();
        let third = self.per_frame.len() / 3;
        Metrics {
            mean_sq_err: self.mean_sq_err(),
            var: mean(self.joints.iter().skip(self.first_counted).map(Welford::variance)),
            mpjpe_mm: mean(joints.iter().skip(self.first_counted).map(|j| j.mpjpe_mm)),
            max_joint_gap_mm: has_links.then_some(self.max_gap * self.mm_per_unit),
            diverged: diverged_at.is_some(),
            diverged_at_frame: diverged_at,
            fell_at_frame: None,
            cuts: Vec::new(),
            external_wrench: ExternalWrench::default(),
            contact: ContactMetrics::default(),
            plausibility: None,
            frames: self.frames(),
            wall_seconds,
            worst: self.worst.map(|(e, j, f)| Worst { joint: names[j].clone(), frame: f, sq_err: e }),
            growth: Growth {
                slope_per_s: slope(&self.per_frame, dt),
                first_third: mean(self.per_frame[..third].iter().copied()),
                last_third: mean(self.per_frame[self.per_frame.len() - third..].iter().copied()),
                first_third_median: median(&self.per_frame[..third]),
                last_third_median: median(&self.per_frame[self.per_frame.len() - third..]),
            },
            joints,
        }
    }
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { 0.0 } else { s / n as f64 }
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// Least-squares slope of `y` against time `i·dt`.
fn slope(y: &[f64], dt: f64) -> f64 {
    let n = y.len() as f64;
    if y.len() < 2 {
        return 0.0;
    }
    let t_mean = (n - 1.0) / 2.0 * dt;
    let y_mean = y.iter().sum::<f64>() / n;
    let (mut num, mut den) = (0.0, 0.0);
    for (i, &v) in y.iter().enumerate() {
        let dt_i = i as f64 * dt - t_mean;
        num += dt_i * (v - y_mean);
        den += dt_i * dt_i;
    }
    num / den
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq4_is_the_mean_over_joints_of_per_joint_means() {
        let mut t = ErrorTracker::new(2, 10.0);
        t.push_frame(1, &[1.0, 4.0]);
        t.push_frame(2, &[3.0, 4.0]);
        let m = t.finish(&["a".into(), "b".into()], 0.5, false, None, 0.0);
        assert_eq!(m.mean_sq_err, (2.0 + 4.0) / 2.0);
        assert_eq!(m.joints[0].var, 2.0);
        assert_eq!(m.joints[1].var, 0.0);
        assert_eq!(m.var, 1.0);
        assert_eq!(m.worst.unwrap().frame, 1);
        assert!((m.joints[1].mpjpe_mm - 20.0).abs() < 1e-12);
        assert_eq!(m.max_joint_gap_mm, None);
        assert!((m.growth.slope_per_s - 1.0 / 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_joint_left_out_keeps_its_own_figures_and_leaves_the_means() {
        let mut t = ErrorTracker::new(2, 10.0).counting_from(1);
        t.push_frame(1, &[9.0, 1.0]);
        t.push_frame(2, &[9.0, 4.0]);
        let m = t.finish(&["mover".into(), "hips".into()], 0.5, false, None, 0.0);
        assert_eq!(m.mean_sq_err, 2.5);
        assert_eq!(m.var, 4.5, "the hips' sample variance");
        assert!((m.mpjpe_mm - 15.0).abs() < 1e-12);
        assert_eq!(m.joints[0].mean_sq_err, 9.0, "its own statistics stay");
        let worst = m.worst.unwrap();
        assert_eq!((worst.joint.as_str(), worst.frame), ("hips", 2));
        assert!((m.growth.slope_per_s - 3.0 / 0.5).abs() < 1e-12);
    }
}
