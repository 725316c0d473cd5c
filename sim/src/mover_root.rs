//! Ground-level mover roots: rigs whose root joint is not a body part but a handle on the
//! floor that carries the whole figure.
//!
//! Reallusion's iClone / Character Creator rigs (`RL_BoneRoot`) and Unreal-style rigs (`root`)
//! put such a joint under the figure, with the pelvis hanging from it by a bone of hip height.
//! Taken as a body it would be a sphere on the floor joined to the pelvis by a 1 m "bone" that
//! takes the trunk's mass, touches the ground, and gets the root's residual; and the floor
//! would be fitted through it, under the feet. So a mover root gets no body: the joint it
//! carries (the pelvis) is the figure's root, the mover keeps the capture's offset from it, and
//! it takes no part in the floor fit or the plausibility measures.
//!
//! A root is a mover when it carries exactly one joint, which has joints of its own, and sits
//! at the bottom of the figure in all but a few frames ([`MOVER_FRAME_SHARE`]; within
//! [`MOVER_TOLERANCE`] of its lowest other joint): a real pelvis root always has legs below it and several bones leaving it. (A root
//! with rotation channels only, bvhio's `joint_Root` at the origin under a walking figure whose
//! hips carry the translation, is one too.)

use crate::prepared::PreparedCapture;
use mocapsim_bvh::UpAxis;
use std::ops::Range;

/// A mover root may sit this fraction of the figure's height above its lowest other joint
/// (a toe on the floor level with it).
pub const MOVER_TOLERANCE: f64 = 0.01;

/// The share of frames in which a mover root must be at the bottom of the figure: a foot's
/// glitch below it in a frame or two does not make it a body part.
pub const MOVER_FRAME_SHARE: f64 = 0.98;

/// The joint a ground-level mover root carries (its only child), or `None` when joint 0 is
/// a body part. Judged over motion frames `frames` along `up` (a run judges every motion frame
/// of the capture, so that `--frames` does not change the bodies).
pub fn mover_carrier(capture: &PreparedCapture, up: UpAxis, frames: Range<usize>) -> Option<usize> {
    let mut children = (1..capture.joint_count()).filter(|&j| capture.parent[j] == Some(0));
    let carrier = children.next()?;
    let carries_bones = (1..capture.joint_count()).any(|j| capture.parent[j] == Some(carrier));
    if children.next().is_some() || !carries_bones || capture.parent[0].is_some() || frames.is_empty() {
        return None;
    }
    let u = up.vector();
    let tolerance = MOVER_TOLERANCE * capture.units_by_axis[up.axis.index()].height_units;
    let at_bottom = |k: usize| {
        let p = capture.positions(k);
        let lowest_other = p[1..].iter().map(|q| q.dot(u)).fold(f64::INFINITY, f64::min);
        p[0].dot(u) <= lowest_other + tolerance
    };
    let total = frames.len();
    let at_bottom_frames = frames.filter(|&k| at_bottom(k)).count();
    (at_bottom_frames as f64 >= MOVER_FRAME_SHARE * total as f64).then_some(carrier)
}

/// The joints that make the figure: all of them, or all but a ground-level mover root (joint
/// 0), which stands apart. What the floor fit, the plausibility measures, the means over joints
/// and the joint lists go by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureJoints {
    /// Every joint.
    All,
    /// Every joint but the root, a mover.
    ButMoverRoot,
}

impl FigureJoints {
    /// The figure's joints for a rig whose mover root carries `carrier` (see [`mover_carrier`]).
    pub fn for_carrier(carrier: Option<usize>) -> FigureJoints {
        if carrier.is_some() { FigureJoints::ButMoverRoot } else { FigureJoints::All }
    }

    /// The first joint index of the figure (the figure's joints are `first()..`).
    pub fn first(self) -> usize {
        match self {
            FigureJoints::All => 0,
            FigureJoints::ButMoverRoot => 1,
        }
    }

    /// Whether joint `j` is one of the figure's.
    pub fn contains(self, j: usize) -> bool {
        j >= self.first()
    }
}
