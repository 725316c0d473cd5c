//! How physical a run was: the external ("hand of god") wrench the controller used, the share
//! of the weight the ground carried, joint torques, and the usual plausibility measures of
//! physics-based motion work (PhysDiff's penetration, floating and foot skating).

use crate::floor::FloorPlane;
use crate::mover_root::FigureJoints;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A foot joint counts as on the ground within this height (m) of the floor.
pub const SKATE_HEIGHT: f64 = 0.02;

/// A joint is a foot joint when it is within [`SKATE_HEIGHT`] of the floor in at least this
/// fraction of the capture's frames.
pub const FOOT_FRACTION: f64 = 0.1;

/// The external force and torque a controller applied, summed over bodies (for `torque`, the
/// root's residual alone).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ExternalWrench {
    /// Mean over frames of |Σ F| as % of the figure's weight M·g.
    pub force_mean_pct_weight: f64,
    /// Largest |Σ F| as % of M·g.
    pub force_max_pct_weight: f64,
    /// Mean over frames of the external torque about the centre of mass, % of M·g·H.
    pub torque_mean_pct: f64,
    /// Largest external torque about the centre of mass, % of M·g·H.
    pub torque_max_pct: f64,
}

/// What the ground carried.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactMetrics {
    /// Mean over frames of the ground reaction force along the ground's normal, % of M·g.
    pub mean_pct_weight: f64,
    /// Largest ground reaction force (magnitude), % of M·g.
    pub max_pct_weight: f64,
}

/// Plausibility of one motion against the floor.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlausibilityStats {
    /// Mean depth of the lowest joint below the floor over the frames where it is below, mm.
    pub penetration_mm: f64,
    /// The frames [`PlausibilityStats::penetration_mm`] averages over: those where the lowest
    /// joint is below the floor. A few landings can make a large mean of a handful of frames.
    #[serde(default)]
    pub penetration_frames: usize,
    /// The lowest joint's deepest point below the floor over the run, mm (0 when it never is).
    #[serde(default)]
    pub penetration_max_mm: f64,
    /// Mean height of the lowest joint above the floor over the frames where it is above, mm.
    pub float_mm: f64,
    /// Mean horizontal move per frame of a foot joint within [`SKATE_HEIGHT`] of the floor in
    /// both frames, mm.
    pub skate_mm: f64,
}

/// Plausibility of the simulated motion and of the capture against the same floor.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Plausibility {
    /// The simulated joints.
    pub sim: PlausibilityStats,
    /// The capture's joints.
    pub capture: PlausibilityStats,
}

/// Running sums for one motion's plausibility.
#[derive(Debug, Clone, Default)]
struct MotionPlausibility {
    below: (f64, usize),
    deepest: f64,
    above: (f64, usize),
    skate: (f64, usize),
    previous: Option<Vec<DVec3>>,
}

impl MotionPlausibility {
    fn push(&mut self, points: &[DVec3], floor: &FloorPlane, feet: &[usize], units_per_m: f64, joints: FigureJoints) {
        let lowest = points[joints.first()..].iter().map(|p| floor.height_of(*p)).fold(f64::INFINITY, f64::min);
        if lowest < 0.0 {
            self.below.0 -= lowest;
            self.below.1 += 1;
            self.deepest = self.deepest.max(-lowest);
        } else if lowest.is_finite() {
            self.above.0 += lowest;
            self.above.1 += 1;
        }
        let near = SKATE_HEIGHT * units_per_m;
        if let Some(prev) = &self.previous {
            for &j in feet {
                let (a, b) = (prev[j], points[j]);
                if floor.height_of(a) < near && floor.height_of(b) < near {
                    let d = b - a;
                    self.skate.0 += (d - d.dot(floor.normal) * floor.normal).length();
                    self.skate.1 += 1;
                }
            }
        }
        self.previous = Some(points.to_vec());
    }

    fn finish(&self, mm_per_unit: f64) -> PlausibilityStats {
        let mean = |(s, n): (f64, usize)| if n == 0 { 0.0 } else { s / n as f64 * mm_per_unit };
        PlausibilityStats {
            penetration_mm: mean(self.below),
            penetration_frames: self.below.1,
            penetration_max_mm: self.deepest * mm_per_unit,
            float_mm: mean(self.above),
            skate_mm: mean(self.skate),
        }
    }
}

/// Accumulates plausibility for the simulated and the captured joints.
#[derive(Debug, Clone)]
pub struct PlausibilityTracker {
    floor: FloorPlane,
    joints: FigureJoints,
    feet: Vec<usize>,
    units_per_m: f64,
    sim: MotionPlausibility,
    capture: MotionPlausibility,
}

impl PlausibilityTracker {
    /// A tracker against `floor` (file units) of the figure's `joints` (a mover root stands
    /// apart), for the foot joints `feet`; `metres_per_unit` converts file units to metres.
    pub fn new(floor: FloorPlane, joints: FigureJoints, feet: Vec<usize>, metres_per_unit: f64) -> Self {
        PlausibilityTracker { floor, joints, feet, units_per_m: 1.0 / metres_per_unit, sim: Default::default(), capture: Default::default() }
    }

    /// The foot joints of a capture among `joints`: those within [`SKATE_HEIGHT`] of `floor`
    /// in at least [`FOOT_FRACTION`] of the `frames` (each a slice of joint positions).
    pub fn foot_joints<'a>(frames: impl Iterator<Item = &'a [DVec3]>, floor: &FloorPlane, joints: FigureJoints, metres_per_unit: f64) -> Vec<usize> {
        let near = SKATE_HEIGHT / metres_per_unit;
        let mut counts: Vec<usize> = Vec::new();
        let mut total = 0usize;
        for p in frames {
            counts.resize(p.len(), 0);
            for (c, q) in counts.iter_mut().zip(p) {
                *c += usize::from(floor.height_of(*q) < near);
            }
            total += 1;
        }
        counts
            .iter()
            .enumerate()
            .skip(joints.first())
            .filter(|(_, c)| total > 0 && **c as f64 >= FOOT_FRACTION * total as f64)
            .map(|(j, _)| j)
            .collect()
    }

    /// Adds one frame: the simulated and the captured joint positions (file units).
    pub fn push(&mut self, sim: &[DVec3], capture: &[DVec3]) {
        self.sim.push(sim, &self.floor, &self.feet, self.units_per_m, self.joints);
        self.capture.push(capture, &self.floor, &self.feet, self.units_per_m, self.joints);
    }

    /// A cut in the motion: the next frame's foot moves are not counted as skating.
    pub fn cut(&mut self) {
        self.sim.previous = None;
        self.capture.previous = None;
    }

    /// The measures so far.
    pub fn finish(&self) -> Plausibility {
        let mm = 1000.0 / self.units_per_m;
        Plausibility { sim: self.sim.finish(mm), capture: self.capture.finish(mm) }
    }
}

/// Accumulates the external wrench, the ground's share and the joint torques.
#[derive(Debug, Clone)]
pub struct WrenchTracker {
    weight: f64,
    torque_scale: f64,
    frames: usize,
    force: (f64, f64),
    torque: (f64, f64),
    ground: (f64, f64),
    joint_sq: Vec<f64>,
    joint_peak: Vec<f64>,
    joint_samples: Vec<usize>,
    joint_limited: Vec<usize>,
    has_torques: bool,
}

impl WrenchTracker {
    /// A tracker for a figure of weight `weight` (M·g) and height `height` (simulation units)
    /// with `joints` joints; `has_torques` when the law applies joint torques.
    pub fn new(weight: f64, height: f64, joints: usize, has_torques: bool) -> Self {
        WrenchTracker {
            weight: weight.max(f64::MIN_POSITIVE),
            torque_scale: (weight * height).max(f64::MIN_POSITIVE),
            frames: 0,
            force: (0.0, 0.0),
            torque: (0.0, 0.0),
            ground: (0.0, 0.0),
            joint_sq: vec![0.0; joints],
            joint_peak: vec![0.0; joints],
            joint_samples: vec![0; joints],
            joint_limited: vec![0; joints],
            has_torques,
        }
    }

    /// Adds one frame: the external force and its torque about the centre of mass, the ground
    /// reaction force, and the ground's normal.
    pub fn push_frame(&mut self, force: DVec3, torque: DVec3, ground: DVec3, normal: DVec3) {
        let f = force.length() / self.weight * 100.0;
        let t = torque.length() / self.torque_scale * 100.0;
        self.frames += 1;
        self.force = (self.force.0 + f, self.force.1.max(f));
        self.torque = (self.torque.0 + t, self.torque.1.max(t));
        self.ground = (self.ground.0 + ground.dot(normal) / self.weight * 100.0, self.ground.1.max(ground.length() / self.weight * 100.0));
    }

    /// Adds one link's torque at `joint` this frame, and whether it hit its limit.
    pub fn push_joint_torque(&mut self, joint: usize, torque: f64, limited: bool) {
        self.joint_sq[joint] += torque * torque;
        self.joint_peak[joint] = self.joint_peak[joint].max(torque);
        self.joint_samples[joint] += 1;
        self.joint_limited[joint] += usize::from(limited);
    }

    /// The external wrench and contact measures.
    pub fn finish(&self) -> (ExternalWrench, ContactMetrics) {
        let n = self.frames.max(1) as f64;
        (
            ExternalWrench {
                force_mean_pct_weight: self.force.0 / n,
                force_max_pct_weight: self.force.1,
                torque_mean_pct: self.torque.0 / n,
                torque_max_pct: self.torque.1,
            },
            ContactMetrics { mean_pct_weight: self.ground.0 / n, max_pct_weight: self.ground.1 },
        )
    }

    /// RMS and peak torque at `joint` (`None` when the law applies no joint torques or no link
    /// sits there), and the frames it hit its limit.
    pub fn joint(&self, joint: usize) -> (Option<f64>, Option<f64>, usize) {
        if !self.has_torques || self.joint_samples[joint] == 0 {
            return (None, None, 0);
        }
        ((self.joint_sq[joint] / self.joint_samples[joint] as f64).sqrt().into(), Some(self.joint_peak[joint]), self.joint_limited[joint])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::FloorFit;
    use mocapsim_bvh::UpAxis;

    #[test]
    fn penetration_is_the_mean_depth_over_the_frames_below_with_their_count_and_the_deepest() {
        // Metre units, a level floor at 0; one joint; the capture stays 1 cm up.
        let floor = FloorPlane::level(UpAxis::Y, 0.0, FloorFit::Lowest);
        let mut t = PlausibilityTracker::new(floor, FigureJoints::All, Vec::new(), 1.0);
        let up = DVec3::new(0.0, 0.01, 0.0);
        for y in [0.01, -0.002, 0.005, -0.006] {
            t.push(&[DVec3::new(0.0, y, 0.0)], &[up]);
        }
        let p = t.finish();
        assert!((p.sim.penetration_mm - 4.0).abs() < 1e-9, "{p:?}");
        assert_eq!(p.sim.penetration_frames, 2);
        assert!((p.sim.penetration_max_mm - 6.0).abs() < 1e-9, "{p:?}");
        assert!((p.sim.float_mm - 7.5).abs() < 1e-9, "{p:?}");
        assert_eq!((p.capture.penetration_frames, p.capture.penetration_max_mm), (0, 0.0));
    }
}
