//! A capture prepared for simulation: forward kinematics of every motion frame, computed once
//! and shared by every run on it (the tuner runs hundreds).

use glam::{DQuat, DVec3};
use mocapsim_bvh::{Axis, Capture, Pose, Skeleton, UnitGuess, UpAxis, sample_poses, units_from, up_axis_from};
use rayon::prelude::*;

/// A joint whose local translation strays more than this fraction of the figure's height from
/// its first value is floating.
pub const FLOATING_TOLERANCE: f64 = 1e-3;

/// The figure's largest extent over sampled poses.
fn samples_height(samples: &[Pose]) -> f64 {
    samples
        .iter()
        .map(|p| {
            let lo = p.positions.iter().fold(DVec3::splat(f64::INFINITY), |a, &b| a.min(b));
            let hi = p.positions.iter().fold(DVec3::splat(f64::NEG_INFINITY), |a, &b| a.max(b));
            (hi - lo).max_element()
        })
        .fold(0.0, f64::max)
}

/// Frames of forward kinematics one rayon task takes at least (a short capture stays on one
/// thread).
const FK_FRAMES_PER_TASK: usize = 256;

/// The figure's height along each axis in `samples` with the root (entry 0) moved onto its
/// first child, so that it adds nothing to the extent.
fn heights_without_root(sk: &Skeleton, mut samples: Vec<Pose>) -> [f64; 3] {
    if let Some(child) = (1..sk.len()).find(|&e| sk.joint(e).parent == Some(0)) {
        for pose in &mut samples {
            pose.positions[0] = pose.positions[child];
        }
    }
    [Axis::X, Axis::Y, Axis::Z].map(|axis| units_from(&samples, UpAxis { axis, negative: false }).height_units)
}

/// World positions and orientations of every joint (End Sites left out) for every motion frame,
/// in the file's units and axes, plus what was guessed about the capture.
#[derive(Debug, Clone)]
pub struct PreparedCapture {
    /// Where the capture came from (for messages).
    pub source: String,
    /// Joint names (ROOT and JOINT entries), in file order.
    pub names: Vec<String>,
    /// Parent joint of each joint.
    pub parent: Vec<Option<usize>>,
    /// Whether each joint has rotation channels (joints without are rigid on their parent).
    pub has_rotation: Vec<bool>,
    /// Each joint's local translation at the first motion frame (its OFFSET, or the position
    /// channels' value), which sets its bone's length.
    pub bone_offset: Vec<DVec3>,
    /// Each joint's End Site OFFSET (the first, where a joint has several), file units; `None`
    /// for a joint without one. A foot's End Site is where its toes end.
    pub end_site: Vec<Option<DVec3>>,
    /// Joints whose position channels move them relative to their parent during the motion
    /// (a root's translation carried by a child joint): no rigid bone can span them, so they
    /// get free bodies of their own, like roots.
    pub floating: Vec<bool>,
    /// File frame number of motion frame 0.
    pub first_frame: usize,
    /// Seconds per frame.
    pub frame_time: f64,
    /// The guessed up axis.
    pub up_guess: UpAxis,
    /// The guessed units along the guessed up axis.
    pub units_guess: UnitGuess,
    /// The unit guess along each axis (X, Y, Z), for an up axis the user gives.
    pub units_by_axis: [UnitGuess; 3],
    /// The figure's height along each axis (file units, as [`UnitGuess::height_units`])
    /// without its root joint: the height of a figure whose root is a ground-level mover
    /// standing apart from it (see [`crate::mover_root`]).
    pub heights_without_root: [f64; 3],
    frames: usize,
    positions: Vec<DVec3>,
    rotations: Vec<DQuat>,
}

impl PreparedCapture {
    /// Runs forward kinematics over the capture's motion frames.
    pub fn new(capture: &Capture) -> PreparedCapture {
        let sk = &capture.bvh.skeleton;
        let entries: Vec<usize> = sk.joint_indices().collect();
        let mut joint_of_entry = vec![usize::MAX; sk.len()];
        for (k, &e) in entries.iter().enumerate() {
            joint_of_entry[e] = k;
        }
        let kin = capture.kinematics();
        let range = capture.frames();
        let n = entries.len();
        let mut positions = vec![DVec3::ZERO; range.len() * n];
        let mut rotations = vec![DQuat::IDENTITY; range.len() * n];
        // Each frame on its own (rayon's threads for a long capture; the same numbers on any).
        positions.par_chunks_mut(n.max(1)).zip(rotations.par_chunks_mut(n.max(1))).enumerate().with_min_len(FK_FRAMES_PER_TASK).for_each_init(
            Pose::default,
            |pose, (k, (p, r))| {
                kin.pose_into(range.start + k, pose);
                for (j, &e) in entries.iter().enumerate() {
                    p[j] = pose.positions[e];
                    r[j] = pose.rotations[e];
                }
            },
        );
        let first_row = if range.is_empty() { None } else { Some(capture.bvh.motion.frame(range.start)) };
        let bone_offset: Vec<DVec3> = entries.iter().map(|&e| first_row.map_or(sk.joint(e).offset, |row| kin.local_transform(e, row).0)).collect();
        let samples = sample_poses(&kin);
        let up_guess = up_axis_from(&capture.bvh, &samples);
        let floating = entries
            .iter()
            .zip(&bone_offset)
            .map(|(&e, first): (&usize, &DVec3)| {
                let joint = sk.joint(e);
                let moves = joint.channels.iter().any(|c| c.is_position());
                let tolerance = FLOATING_TOLERANCE * samples_height(&samples);
                moves && range.clone().any(|f| kin.local_transform(e, capture.bvh.motion.frame(f)).0.distance(*first) > tolerance)
            })
            .collect();
        let units_by_axis = [Axis::X, Axis::Y, Axis::Z].map(|axis| units_from(&samples, UpAxis { axis, negative: false }));
        let units_guess = units_by_axis[up_guess.axis.index()].clone();
        let heights_without_root = heights_without_root(sk, samples);
        PreparedCapture {
            source: String::new(),
            names: entries.iter().map(|&e| sk.joint(e).name.clone()).collect(),
            parent: entries.iter().map(|&e| sk.joint(e).parent.map(|p| joint_of_entry[p])).collect(),
            has_rotation: entries.iter().map(|&e| sk.joint(e).channels.iter().any(|c| c.is_rotation())).collect(),
            bone_offset,
            end_site: entries.iter().map(|&e| sk.children(e).find(|&c| sk.joint(c).is_end_site()).map(|c| sk.joint(c).offset)).collect(),
            floating,
            first_frame: range.start,
            frame_time: capture.bvh.motion.frame_time(),
            up_guess,
            units_guess,
            units_by_axis,
            heights_without_root,
            frames: range.len(),
            positions,
            rotations,
        }
    }

    /// The same, naming its source for messages.
    pub fn with_source(mut self, source: impl Into<String>) -> Self {
        self.source = source.into();
        self
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.names.len()
    }

    /// Number of motion frames.
    pub fn frame_count(&self) -> usize {
        self.frames
    }

    /// File frame numbers of the motion frames.
    pub fn file_frames(&self) -> std::ops::Range<usize> {
        self.first_frame..self.first_frame + self.frames
    }

    /// Joint positions (file units) at motion frame `k`.
    pub fn positions(&self, k: usize) -> &[DVec3] {
        let n = self.names.len();
        &self.positions[k * n..(k + 1) * n]
    }

    /// Joint world orientations at motion frame `k`.
    pub fn rotations(&self, k: usize) -> &[DQuat] {
        let n = self.names.len();
        &self.rotations[k * n..(k + 1) * n]
    }

    /// Index of the joint called `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Lowest height of any joint over all frames along `up`, in file units, with the joint
    /// and motion frame where it happens.
    pub fn lowest_point(&self, up: UpAxis) -> Option<(f64, usize, usize)> {
        let u = up.vector();
        let n = self.names.len().max(1);
        self.positions.iter().enumerate().map(|(i, p)| (p.dot(u), i % n, i / n)).min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The figure's height in file units (95th percentile over frames along the guessed up).
    pub fn figure_height(&self) -> f64 {
        self.units_guess.height_units
    }
}
