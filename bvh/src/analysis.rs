//! What a capture is, beyond its syntax: a leading T-pose frame, the up axis, the units.

use crate::Axis;
use crate::fk::{Kinematics, Pose};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Whether frame 0 is a rest pose (T-pose) prepended to the motion, as CMU's cgspeed BVH
/// conversion does.
///
/// Measured on joint positions relative to the root (so Euler-angle wraps and flips do not
/// count), as a fraction of the figure's size: frame 0 is an added T-pose when the jump from
/// frame 0 to frame 1 is large (over 15 % of the figure's size), over 8 times the median
/// frame-to-frame change, and larger than any later change but the top 1 %.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TPoseCheck {
    /// True when frame 0 looks like an added T-pose.
    pub detected: bool,
    /// Largest root-relative joint displacement from frame 0 to frame 1, over the figure's size.
    pub jump: f64,
    /// Median of the same over later frame pairs.
    pub typical: f64,
    /// 99th percentile of the same over later frame pairs.
    pub p99: f64,
    /// True when every rotation value of frame 0 is a whole number (the cgspeed signature).
    pub integer_angles: bool,
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[k]
}

/// Frames examined by [`detect_tpose`]: a T-pose is a property of frame 0, and two seconds of
/// motion at 120 fps give a fair "typical" frame-to-frame change.
pub const TPOSE_WINDOW: usize = 241;

/// Checks frame 0 for an added T-pose (looking at the first [`TPOSE_WINDOW`] frames).
pub fn detect_tpose(kin: &Kinematics<'_>) -> TPoseCheck {
    let bvh = kin.bvh();
    let m = &bvh.motion;
    let mut check = TPoseCheck { detected: false, jump: 0.0, typical: 0.0, p99: 0.0, integer_angles: false };
    let Some(root) = bvh.skeleton.roots().next() else { return check };
    if m.frame_count() < 3 {
        return check;
    }
    let relative = |pose: &Pose| -> Vec<DVec3> { pose.positions.iter().map(|&p| p - pose.positions[root]).collect() };
    let mut pose = Pose::default();
    let mut size: f64 = 0.0;
    let mut previous: Vec<DVec3> = Vec::new();
    let mut steps = Vec::with_capacity(TPOSE_WINDOW);
    for f in 0..m.frame_count().min(TPOSE_WINDOW) {
        kin.pose_into(f, &mut pose);
        let (lo, hi) = bounds(&pose.positions);
        size = size.max((hi - lo).max_element());
        let current = relative(&pose);
        if !previous.is_empty() {
            steps.push(previous.iter().zip(&current).map(|(a, b)| a.distance(*b)).fold(0.0, f64::max));
        }
        previous = current;
    }
    if size <= 0.0 {
        return check;
    }
    let jump = steps[0] / size;
    let mut later: Vec<f64> = steps[1..].iter().map(|s| s / size).collect();
    later.sort_by(f64::total_cmp);
    check.jump = jump;
    check.typical = percentile(&later, 0.5);
    check.p99 = percentile(&later, 0.99);
    check.integer_angles = bvh
        .skeleton
        .joints()
        .iter()
        .flat_map(|j| j.channels.iter().zip(&m.frame(0)[j.channel_columns()]))
        .all(|(c, v)| !c.is_rotation() || v.fract() == 0.0);
    check.detected = jump > 0.15 && jump > 8.0 * check.typical && jump > check.p99;
    check
}

/// Which way is up in a capture. Serialized as text: `"+y"`, `"-z"`, …
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct UpAxis {
    /// The axis.
    pub axis: Axis,
    /// True when up is the negative direction of the axis.
    pub negative: bool,
}

impl UpAxis {
    /// +Y, the BVH convention (CMU, Blender's importer).
    pub const Y: UpAxis = UpAxis { axis: Axis::Y, negative: false };
    /// +Z (some Max/iClone exports).
    pub const Z: UpAxis = UpAxis { axis: Axis::Z, negative: false };

    /// The unit vector pointing up.
    pub fn vector(self) -> DVec3 {
        let mut v = DVec3::ZERO;
        v[self.axis.index()] = if self.negative { -1.0 } else { 1.0 };
        v
    }

    /// `+Y`, `-Z`, …
    pub fn label(self) -> String {
        format!("{}{}", if self.negative { '-' } else { '+' }, self.axis.letter())
    }
}

impl TryFrom<String> for UpAxis {
    type Error = String;

    fn try_from(s: String) -> Result<Self, String> {
        s.parse()
    }
}

impl From<UpAxis> for String {
    fn from(u: UpAxis) -> String {
        u.label().to_ascii_lowercase()
    }
}

impl std::str::FromStr for UpAxis {
    type Err = String;

    /// Parses `y`, `+y`, `-z`, `Z`, …
    fn from_str(s: &str) -> Result<Self, String> {
        let (negative, rest) = match s.as_bytes().first() {
            Some(b'-') => (true, &s[1..]),
            Some(b'+') => (false, &s[1..]),
            _ => (false, s),
        };
        let axis = match rest.to_ascii_lowercase().as_str() {
            "x" => Axis::X,
            "y" => Axis::Y,
            "z" => Axis::Z,
            _ => return Err(format!("not an axis: {s:?} (expected x, y, z, -x, -y or -z)")),
        };
        Ok(UpAxis { axis, negative })
    }
}

/// Up to `n` frame indices spread evenly over the capture.
fn sample_frames(frames: usize, n: usize) -> Vec<usize> {
    if frames <= n {
        return (0..frames).collect();
    }
    (0..n).map(|k| k * (frames - 1) / (n - 1)).collect()
}

fn name_matches(name: &str, words: &[&str]) -> bool {
    let n = name.to_ascii_lowercase();
    words.iter().any(|w| n.contains(w))
}

/// Up to 200 poses spread over the capture (the rest pose when it has no frames), which the
/// up-axis and unit guesses look at.
pub fn sample_poses(kin: &Kinematics<'_>) -> Vec<Pose> {
    let frames = sample_frames(kin.bvh().motion.frame_count(), 200);
    if frames.is_empty() { vec![kin.rest_pose()] } else { frames.iter().map(|&f| kin.pose(f)).collect() }
}

/// Guesses the up axis from the motion: the direction from the feet to the head when joints
/// are named so (`head`, `foot`/`toe`/`ankle`), else the axis along which the body's extent is
/// largest in the median frame, taken as positive.
pub fn guess_up_axis(kin: &Kinematics<'_>) -> UpAxis {
    up_axis_from(kin.bvh(), &sample_poses(kin))
}

/// [`guess_up_axis`] on poses already sampled by [`sample_poses`].
pub fn up_axis_from(bvh: &crate::Bvh, poses: &[Pose]) -> UpAxis {
    let skeleton = &bvh.skeleton;
    let named = |words: &[&str]| -> Vec<usize> { skeleton.joint_indices().filter(|&i| name_matches(&skeleton.joint(i).name, words)).collect() };
    let heads = named(&["head"]);
    let feet = named(&["foot", "toe", "ankle"]);
    if !heads.is_empty() && !feet.is_empty() {
        let mut dir = DVec3::ZERO;
        for p in poses {
            let head = heads.iter().map(|&i| p.positions[i]).sum::<DVec3>() / heads.len() as f64;
            let foot = feet.iter().map(|&i| p.positions[i]).sum::<DVec3>() / feet.len() as f64;
            dir += head - foot;
        }
        let k = dir.abs().max_position();
        if dir[k] != 0.0 {
            return UpAxis { axis: Axis::from_index(k).unwrap_or(Axis::Y), negative: dir[k] < 0.0 };
        }
    }
    let mut extents: [Vec<f64>; 3] = Default::default();
    for p in poses {
        let (lo, hi) = bounds(&p.positions);
        for (k, e) in extents.iter_mut().enumerate() {
            e.push(hi[k] - lo[k]);
        }
    }
    let medians = extents.map(|mut e| {
        e.sort_by(f64::total_cmp);
        percentile(&e, 0.5)
    });
    let k = DVec3::from_array(medians).max_position();
    UpAxis { axis: Axis::from_index(k).unwrap_or(Axis::Y), negative: false }
}

fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    points.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), &p| (lo.min(p), hi.max(p)))
}

/// A guess of the file's length unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitGuess {
    /// Metres per file unit.
    pub metres_per_unit: f64,
    /// What the unit was taken to be (`"CMU units"`, `"centimetres"`, …).
    pub unit: String,
    /// The figure's standing height in file units (95th percentile over frames of its extent
    /// along the up axis).
    pub height_units: f64,
    /// True when no usual unit fits and the figure was assumed 1.7 m tall.
    pub assumed_height: bool,
}

/// Usual units a capture is written in (name, metres per unit).
const UNITS: [(&str, f64); 6] =
    [("metres", 1.0), ("feet", 0.3048), ("CMU units", 0.056444), ("inches", 0.0254), ("centimetres", 0.01), ("millimetres", 0.001)];

/// A figure this tall (m) is typical; units are judged by how close they bring a capture to it.
const TYPICAL_HEIGHT_M: f64 = 1.7;

/// Guesses the unit from the figure's height: the usual unit (metres, feet, CMU's 0.056444 m,
/// inches, centimetres, millimetres) that brings it closest to 1.7 m, provided that gives
/// 0.5–3.5 m; else the scale that makes it exactly 1.7 m.
pub fn guess_units(kin: &Kinematics<'_>, up: UpAxis) -> UnitGuess {
    units_from(&sample_poses(kin), up)
}

/// [`guess_units`] on poses already sampled by [`sample_poses`].
pub fn units_from(poses: &[Pose], up: UpAxis) -> UnitGuess {
    let k = up.axis.index();
    let mut heights: Vec<f64> = poses
        .iter()
        .map(|p| {
            let (lo, hi) = bounds(&p.positions);
            hi[k] - lo[k]
        })
        .collect();
    heights.sort_by(f64::total_cmp);
    let height = percentile(&heights, 0.95);
    let misfit = |scale: f64| (height * scale / TYPICAL_HEIGHT_M).ln().abs();
    let best = UNITS.iter().min_by(|a, b| misfit(a.1).total_cmp(&misfit(b.1)));
    if let Some(&(unit, scale)) = best.filter(|(_, s)| (0.5..=3.5).contains(&(height * s))) {
        return UnitGuess { metres_per_unit: scale, unit: unit.to_string(), height_units: height, assumed_height: false };
    }
    let scale = if height > 0.0 { TYPICAL_HEIGHT_M / height } else { 1.0 };
    UnitGuess { metres_per_unit: scale, unit: "unknown (figure assumed 1.7 m tall)".into(), height_units: height, assumed_height: true }
}
