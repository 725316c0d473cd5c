//! Forward kinematics: the world position and orientation of every joint and End Site.
//!
//! Rotation channels compose in the order the file lists them (`Zrotation Yrotation Xrotation`
//! gives `Rz · Ry · Rx`, angles in degrees, right-handed). A joint's world transform is its
//! parent's world transform times its local one: `p = p_parent + R_parent · t`,
//! `R = R_parent · R_local`.
//!
//! Position channels are where exporters disagree. Blender's importer takes their values as the
//! joint's translation *in place of* its OFFSET ([`PositionChannels::Replace`]); three.js's loader
//! *adds* them to the OFFSET ([`PositionChannels::Add`]). Files of both kinds exist, sometimes
//! both in one file (a Blender-rig root whose channels are deltas over its OFFSET, while its
//! 6-channel children repeat their OFFSETs). The default, [`PositionChannels::Auto`], decides
//! per joint: the channels replace the OFFSET when their values stay closer to the OFFSET than
//! to zero over the capture, and add to it otherwise. When the OFFSET is zero (CMU roots) both
//! readings agree.

use crate::Bvh;
use crate::channel::Channel;
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// How position channel values combine with a joint's OFFSET.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PositionChannels {
    /// Decide per joint from the data (see the module docs).
    #[default]
    Auto,
    /// The values are the translation, in place of the OFFSET (Blender's importer).
    Replace,
    /// The values are added to the OFFSET (three.js's loader).
    Add,
}

impl PositionChannels {
    /// `auto`, `replace` or `add`.
    pub fn name(self) -> &'static str {
        match self {
            PositionChannels::Auto => "auto",
            PositionChannels::Replace => "replace",
            PositionChannels::Add => "add",
        }
    }
}

/// World transforms of every skeleton entry (End Sites included) at one frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pose {
    /// World position of each entry, in the file's units.
    pub positions: Vec<DVec3>,
    /// World orientation of each entry's frame.
    pub rotations: Vec<DQuat>,
}

/// The rotation for one channel value in degrees.
pub fn channel_rotation(channel: Channel, degrees: f64) -> DQuat {
    let a = degrees.to_radians();
    match channel.axis() {
        crate::Axis::X => DQuat::from_rotation_x(a),
        crate::Axis::Y => DQuat::from_rotation_y(a),
        crate::Axis::Z => DQuat::from_rotation_z(a),
    }
}

/// Forward kinematics over one capture, with the position-channel rule resolved per joint.
///
/// ```
/// use mocapsim_bvh::{Bvh, Kinematics, PositionChannels};
/// let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n\
///             MOTION\nFrames: 1\nFrame Time: 0.1\n90\n";
/// let bvh = Bvh::parse(text.as_bytes(), "inline").unwrap();
/// let pose = Kinematics::new(&bvh, PositionChannels::Auto).pose(0);
/// assert!((pose.positions[1] - glam::DVec3::Y).length() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Kinematics<'a> {
    bvh: &'a Bvh,
    replace: Vec<bool>,
}

impl<'a> Kinematics<'a> {
    /// Prepares forward kinematics for `bvh`, resolving [`PositionChannels::Auto`] per joint.
    pub fn new(bvh: &'a Bvh, mode: PositionChannels) -> Self {
        let replace = bvh
            .skeleton
            .joints()
            .iter()
            .enumerate()
            .map(|(i, _)| match mode {
                PositionChannels::Replace => true,
                PositionChannels::Add => false,
                PositionChannels::Auto => channels_look_absolute(bvh, i),
            })
            .collect();
        Kinematics { bvh, replace }
    }

    /// The capture this works on.
    pub fn bvh(&self) -> &'a Bvh {
        self.bvh
    }

    /// The rule applied to joint `index`'s position channels, or `None` if it has none.
    pub fn position_rule(&self, index: usize) -> Option<PositionChannels> {
        let has = self.bvh.skeleton.joint(index).channels.iter().any(|c| c.is_position());
        has.then(|| if self.replace[index] { PositionChannels::Replace } else { PositionChannels::Add })
    }

    /// Local translation and rotation of entry `index` for a motion row.
    pub fn local_transform(&self, index: usize, row: &[f64]) -> (DVec3, DQuat) {
        let joint = self.bvh.skeleton.joint(index);
        let mut t = joint.offset;
        let mut r = DQuat::IDENTITY;
        for (channel, &value) in joint.channels.iter().zip(&row[joint.channel_columns()]) {
            match channel {
                Channel::Position(axis) => {
                    let k = axis.index();
                    if self.replace[index] { t[k] = value } else { t[k] += value }
                }
                Channel::Rotation(_) => r *= channel_rotation(*channel, value),
            }
        }
        (t, r)
    }

    /// World transforms of every entry at `frame`.
    pub fn pose(&self, frame: usize) -> Pose {
        let mut pose = Pose::default();
        self.pose_into(frame, &mut pose);
        pose
    }

    /// Like [`Kinematics::pose`], reusing `pose`'s buffers.
    pub fn pose_into(&self, frame: usize, pose: &mut Pose) {
        let row = self.bvh.motion.frame(frame);
        self.pose_from_row(row, pose);
    }

    /// World transforms for an arbitrary motion row (for example an edited one).
    pub fn pose_from_row(&self, row: &[f64], pose: &mut Pose) {
        let joints = self.bvh.skeleton.joints();
        pose.positions.clear();
        pose.rotations.clear();
        for (i, joint) in joints.iter().enumerate() {
            let (t, r) = self.local_transform(i, row);
            let (p, q) = match joint.parent {
                None => (t, r),
                Some(parent) => {
                    let pq = pose.rotations[parent];
                    (pose.positions[parent] + pq * t, (pq * r).normalize())
                }
            };
            pose.positions.push(p);
            pose.rotations.push(q);
        }
    }

    /// The rest pose: every channel zero (offsets only, or the replaced translations at zero).
    pub fn rest_pose(&self) -> Pose {
        let row = vec![0.0; self.bvh.skeleton.channel_count()];
        let mut pose = Pose::default();
        self.pose_from_row(&row, &mut pose);
        pose
    }

    /// World positions of the given entries for every frame, `[frame][k]`.
    pub fn positions_of(&self, entries: &[usize]) -> Vec<Vec<DVec3>> {
        let mut pose = Pose::default();
        (0..self.bvh.motion.frame_count())
            .map(|f| {
                self.pose_into(f, &mut pose);
                entries.iter().map(|&i| pose.positions[i]).collect()
            })
            .collect()
    }
}

/// True when joint `index`'s position channel values stay closer to its OFFSET than to zero.
fn channels_look_absolute(bvh: &Bvh, index: usize) -> bool {
    let joint = bvh.skeleton.joint(index);
    let columns: Vec<(usize, usize)> =
        joint.channels.iter().enumerate().filter(|(_, c)| c.is_position()).map(|(k, c)| (joint.first_channel + k, c.axis().index())).collect();
    if columns.is_empty() {
        return true;
    }
    let (mut to_offset, mut to_zero) = (0.0, 0.0);
    for row in bvh.motion.frames() {
        for &(col, axis) in &columns {
            let v = row[col];
            to_offset += (v - joint.offset[axis]).powi(2);
            to_zero += v * v;
        }
    }
    to_offset <= to_zero
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bvh(text: &str) -> Bvh {
        Bvh::parse(text.as_bytes(), "t").unwrap()
    }

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-9
    }

    /// A two-bone chain; positions worked out by hand for each channel order.
    #[test]
    fn channel_order_is_respected() {
        let text = |order: &str, vals: &str| {
            format!(
                "HIERARCHY\nROOT R\n{{\nOFFSET 0 0 0\nCHANNELS 3 {order}\nJOINT B\n{{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\nEnd Site\n{{\nOFFSET 0 1 0\n}}\n}}\n}}\nMOTION\nFrames: 1\nFrame Time: 1\n{vals} 0 0 0\n"
            )
        };
        // Rz(90) then Rx(90), intrinsic: R = Rz·Rx. x-axis -> Rz·(Rx·x) = Rz·x = y.
        // The End Site offset (0,1,0): Rx·y = z, Rz·z = z. So B at (0,1,0), tip at (0,1,1).
        let b = bvh(&text("Zrotation Xrotation Yrotation", "90 90 0"));
        let p = Kinematics::new(&b, PositionChannels::Auto).pose(0);
        assert!(close(p.positions[1], DVec3::new(0.0, 1.0, 0.0)), "{:?}", p.positions[1]);
        assert!(close(p.positions[2], DVec3::new(0.0, 1.0, 1.0)), "{:?}", p.positions[2]);
        // Order swapped: R = Rx·Rz. x -> Rz·x = y -> Rx·y = z: B at (0,0,1).
        // Tip: Rz·y = -x, Rx·(-x) = -x: tip at (-1,0,1).
        let b = bvh(&text("Xrotation Zrotation Yrotation", "90 90 0"));
        let p = Kinematics::new(&b, PositionChannels::Auto).pose(0);
        assert!(close(p.positions[1], DVec3::new(0.0, 0.0, 1.0)), "{:?}", p.positions[1]);
        assert!(close(p.positions[2], DVec3::new(-1.0, 0.0, 1.0)), "{:?}", p.positions[2]);
        // Y alone: Ry(90) x = -z.
        let b = bvh(&text("Yrotation Xrotation Zrotation", "90 0 0"));
        let p = Kinematics::new(&b, PositionChannels::Auto).pose(0);
        assert!(close(p.positions[1], DVec3::new(0.0, 0.0, -1.0)), "{:?}", p.positions[1]);
    }

    #[test]
    fn child_rotation_composes_with_parent() {
        let text = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\nJOINT B\n{\nOFFSET 2 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\nEnd Site\n{\nOFFSET 3 0 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n90 0 0 -90 0 0\n";
        let b = bvh(text);
        let p = Kinematics::new(&b, PositionChannels::Auto).pose(0);
        // Root turns +90 about z: B at (0,2,0); B turns back -90, so the tip goes along +x.
        assert!(close(p.positions[1], DVec3::new(0.0, 2.0, 0.0)));
        assert!(close(p.positions[2], DVec3::new(3.0, 2.0, 0.0)));
        assert!((p.rotations[2].angle_between(DQuat::IDENTITY)).abs() < 1e-9);
    }

    fn six_channel_child(offset: &str, values: &str) -> Bvh {
        bvh(&format!(
            "HIERARCHY\nROOT R\n{{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nJOINT C\n{{\nOFFSET {offset}\nCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\nEnd Site\n{{\nOFFSET 0 1 0\n}}\n}}\n}}\nMOTION\nFrames: 1\nFrame Time: 1\n10 0 0 {values} 0 0 0\n"
        ))
    }

    #[test]
    fn position_channels_replace_or_add() {
        let b = six_channel_child("0 5 0", "0 5 0");
        let replace = Kinematics::new(&b, PositionChannels::Replace).pose(0);
        let add = Kinematics::new(&b, PositionChannels::Add).pose(0);
        assert!(close(replace.positions[1], DVec3::new(10.0, 5.0, 0.0)));
        assert!(close(add.positions[1], DVec3::new(10.0, 10.0, 0.0)));
        // Values equal to the OFFSET: auto reads them as absolute.
        let auto = Kinematics::new(&b, PositionChannels::Auto);
        assert_eq!(auto.position_rule(1), Some(PositionChannels::Replace));
        assert_eq!(auto.pose(0), replace);
        // Values near zero under a large OFFSET: auto reads them as deltas.
        let b = six_channel_child("0 5 0", "0.1 -0.2 0");
        let auto = Kinematics::new(&b, PositionChannels::Auto);
        assert_eq!(auto.position_rule(1), Some(PositionChannels::Add));
        assert!(close(auto.pose(0).positions[1], DVec3::new(10.1, 4.8, 0.0)));
        assert_eq!(auto.position_rule(2), None);
    }
}
