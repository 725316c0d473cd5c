//! Writing a simulated motion back to BVH: the original hierarchy, rotation channel orders and
//! frame time, with new channel values whose forward kinematics reproduce the simulated joint
//! positions.
//!
//! Readers disagree on position channels: Blender's importer takes their values in place of
//! the OFFSET, three.js adds them to it. So the export writes no joint whose reading depends on
//! that: a root with position channels gets a zero OFFSET and its world translation in the
//! channels; a joint that moves relative to its parent (a floating one) a zero OFFSET and its
//! local translation in the channels (all three axes); every other joint its constant local
//! translation as the OFFSET and rotation channels only (constant position channels are
//! dropped). `replace` and `add` then give the same positions.
//!
//! Per frame, every joint's world rotation starts from a prior: the orientation of the
//! capsules that start at it (skeleton models), or the capture's own rotation when no body
//! starts there (the independent model, leaves, joints whose children sit on them). The prior
//! is then turned so that its bone points at the simulated child joint — measured from the
//! parent's re-computed position, so errors do not add up along chains — by the shortest
//! swing for one bone (keeping the prior's twist) and by a least-squares fit (Kabsch) for
//! several. Moving joints get the translation that puts them where the simulation has them.
//! Rotations go back into each joint's own channel order, unwrapped by whole turns towards the
//! capture's own values so curves stay continuous in an editor.
//!
//! A simulated joint is not always where a rigid rig can put it: the independent model's free
//! spheres drift along their bones, the skeleton model's capsules part, and the links of the
//! constrained model (and, carrying the figure's weight, of the torque controller) open by
//! fractions of a millimetre to millimetres; one rotation cannot fit several children that
//! move apart either. Under [`ExportJoints::Exact`] (the default) a joint that the rotations
//! leave farther than [`STRETCH_TOLERANCE_M`] from where the run has it is written as moving
//! (zero OFFSET, translation channels), until every joint is within it. [`ExportJoints::Rigid`]
//! keeps every OFFSET and writes the closest rotations only.
//!
//! When the run starts right after a dropped T-pose frame, that frame is kept as frame 0, so
//! the exported file numbers its frames like the original.

use crate::prepared::PreparedCapture;
use crate::run::RunOutput;
use glam::{DMat3, DQuat, DVec3, EulerRot};
use mocapsim_bvh::{Axis, Bvh, Capture, Channel, Joint, Kinematics, Motion, Skeleton, channel_rotation};
use rapier3d::na;

/// Why a simulated run cannot be exported.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ExportError {
    /// The run did not record body poses.
    #[error("the run recorded no body poses (simulate with poses recorded to export)")]
    NoPoses,
    /// The run and the capture do not belong together.
    #[error("the run does not match the capture: {0}")]
    Mismatch(String),
    /// A recorded pose is not a finite number (a capture whose values no body can take).
    #[error("the simulated motion is not finite at frame {frame}: nothing a BVH reader can read")]
    NotFinite {
        /// File frame number.
        frame: usize,
    },
}

/// Rotations closer than this to each other count as one direction (radians, squared norm).
const PARALLEL: f64 = 1e-10;

/// The shortest rotation taking direction `from` to direction `to`.
fn swing(from: DVec3, to: DVec3) -> DQuat {
    let (a, b) = (from.normalize_or_zero(), to.normalize_or_zero());
    if a == DVec3::ZERO || b == DVec3::ZERO {
        return DQuat::IDENTITY;
    }
    DQuat::from_rotation_arc(a, b)
}

/// The rotation `R` minimising `Σ w·|R·rest − target|²` (Kabsch), or `None` when the rest
/// vectors are all parallel (then the fit leaves a twist free).
fn kabsch(pairs: &[(DVec3, DVec3)]) -> Option<DQuat> {
    let mut h = na::Matrix3::<f64>::zeros();
    for (rest, target) in pairs {
        let (r, t) = (na::Vector3::new(rest.x, rest.y, rest.z), na::Vector3::new(target.x, target.y, target.z));
        h += t * r.transpose();
    }
    let first = pairs.first()?.0.normalize_or_zero();
    if pairs.iter().all(|(r, _)| r.normalize_or_zero().cross(first).length_squared() < PARALLEL) {
        return None;
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let mut d = na::Matrix3::identity();
    if (u * v_t).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = u * d * v_t;
    let m = DMat3::from_cols_array(&[r[(0, 0)], r[(1, 0)], r[(2, 0)], r[(0, 1)], r[(1, 1)], r[(2, 1)], r[(0, 2)], r[(1, 2)], r[(2, 2)]]);
    Some(DQuat::from_mat3(&m).normalize())
}

/// The sign-aligned mean of unit quaternions.
fn mean_rotation(qs: &[DQuat]) -> Option<DQuat> {
    let first = *qs.first()?;
    let sum = qs.iter().fold(glam::DVec4::ZERO, |acc, q| {
        let v = glam::DVec4::from(*q);
        acc + if v.dot(glam::DVec4::from(first)) < 0.0 { -v } else { v }
    });
    Some(DQuat::from_vec4(sum).normalize())
}

/// `EulerRot` for three distinct rotation axes in BVH order (intrinsic, as BVH composes them).
fn euler_order(axes: [Axis; 3]) -> Option<EulerRot> {
    use Axis::*;
    Some(match axes {
        [X, Y, Z] => EulerRot::XYZ,
        [X, Z, Y] => EulerRot::XZY,
        [Y, X, Z] => EulerRot::YXZ,
        [Y, Z, X] => EulerRot::YZX,
        [Z, X, Y] => EulerRot::ZXY,
        [Z, Y, X] => EulerRot::ZYX,
        _ => return None,
    })
}

/// `angle` plus whole turns, as close as possible to `near` (degrees).
fn unwrap_towards(angle: f64, near: f64) -> f64 {
    angle + ((near - angle) / 360.0).round() * 360.0
}

/// The angles (degrees) of a joint's rotation channels that give `local`, unwrapped towards
/// `previous` (the capture's values for the frame). Joints with fewer than three rotation
/// channels get the angles of the closest rotation they can express.
fn rotation_angles(axes: &[Axis], local: DQuat, previous: &[f64]) -> Vec<f64> {
    let angles: Vec<f64> = match axes.len() {
        0 => Vec::new(),
        3 => match euler_order([axes[0], axes[1], axes[2]]) {
            Some(order) => {
                let (a, b, c) = local.to_euler(order);
                vec![a, b, c]
            }
            None => vec![0.0; 3],
        },
        1 => {
            // The twist of `local` about the one axis.
            let mut v = DVec3::ZERO;
            v[axes[0].index()] = 1.0;
            let proj = DVec3::new(local.x, local.y, local.z).dot(v);
            vec![2.0 * proj.atan2(local.w)]
        }
        _ => {
            // Two axes: decompose with the missing axis last and drop it.
            let missing = [Axis::X, Axis::Y, Axis::Z].into_iter().find(|a| !axes.contains(a)).unwrap_or(Axis::X);
            match euler_order([axes[0], axes[1], missing]) {
                Some(order) => {
                    let (a, b, _) = local.to_euler(order);
                    vec![a, b]
                }
                None => vec![0.0; 2],
            }
        }
    };
    angles.iter().zip(previous).map(|(a, p)| unwrap_towards(a.to_degrees(), *p)).collect()
}

/// How a joint's translation is written.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Translation {
    /// Constant relative to its parent: written as the OFFSET, no position channels.
    Fixed(DVec3),
    /// Moving (a root with position channels, a floating joint): zero OFFSET on the axes with a
    /// channel, and absolute translation values in all three position channels.
    Moving,
}

/// The exported hierarchy: each joint's OFFSET and channels under its [`Translation`] rule;
/// rotation channels keep their order, End Sites their offsets.
fn exported_skeleton(sk: &Skeleton, rules: &[Option<Translation>]) -> Result<Skeleton, ExportError> {
    let mut column = 0;
    let mut joints = Vec::with_capacity(sk.len());
    for (joint, rule) in sk.joints().iter().zip(rules) {
        let (offset, channels) = match rule {
            None => (joint.offset, Vec::new()),
            Some(Translation::Fixed(t)) => (*t, joint.channels.iter().copied().filter(|c| c.is_rotation()).collect()),
            Some(Translation::Moving) => (DVec3::ZERO, moving_channels(&joint.channels)),
        };
        joints.push(Joint { name: joint.name.clone(), kind: joint.kind, parent: joint.parent, offset, channels, first_channel: column });
        column += joints.last().map_or(0, |j: &Joint| j.channels.len());
    }
    Skeleton::new(joints).map_err(ExportError::Mismatch)
}

/// A moving joint's channels: its own, with any missing position axes added after its last
/// position channel (so every reader takes the whole translation from the channels; Blender
/// reads a missing one as zero, not as the OFFSET).
fn moving_channels(channels: &[Channel]) -> Vec<Channel> {
    let missing: Vec<Channel> = [Axis::X, Axis::Y, Axis::Z].into_iter().map(Channel::Position).filter(|c| !channels.contains(c)).collect();
    let last = channels.iter().rposition(|c| c.is_position()).map_or(0, |i| i + 1);
    let mut out = channels[..last].to_vec();
    out.extend(missing);
    out.extend_from_slice(&channels[last..]);
    out
}

/// One exported motion row: per joint its translation (used by moving joints) and its rotation
/// channels' angles in order.
fn exported_row(sk: &Skeleton, rows: &[(DVec3, Vec<f64>)], out: &mut Vec<f64>) {
    for (joint, (translation, angles)) in sk.joints().iter().zip(rows) {
        let mut angles = angles.iter();
        for c in &joint.channels {
            out.push(match c {
                Channel::Position(axis) => translation[axis.index()],
                Channel::Rotation(_) => angles.next().copied().unwrap_or(0.0),
            });
        }
    }
}

/// A BVH of the simulated motion for `capture` (the run `output` on `prepared`, recorded with
/// poses).
///
/// The file reads the same under every position-channel rule: a root with position channels
/// gets a zero OFFSET and its world translation in the channels; a joint that moves relative
/// to its parent (a floating one) a zero OFFSET and its local translation in the channels; every
/// other joint its constant local translation as the OFFSET and rotation channels only.
/// Blender's importer (values in place of the OFFSET), three.js's (values added to it) and our
/// own parser so see the same motion.
///
/// Joints the run moved off a rigid rig get translation channels ([`ExportJoints::Exact`]);
/// [`simulated_bvh_with`] chooses.
pub fn simulated_bvh(capture: &Capture, prepared: &PreparedCapture, output: &RunOutput) -> Result<Bvh, ExportError> {
    simulated_bvh_with(capture, prepared, output, ExportJoints::Exact)
}

/// How an export writes the joints that a run moved off a rigid rig.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum ExportJoints {
    /// Every joint within [`STRETCH_TOLERANCE_M`] of the run: a joint the rotations cannot
    /// place there gets a zero OFFSET and translation channels.
    #[default]
    Exact,
    /// No joint made moving for the run's sake: every joint keeps its constant translation
    /// (the file's OFFSET, or the constant value of position channels it had) as the OFFSET and
    /// rotation channels only; a root with position channels and a floating joint keep theirs.
    /// A clean rig, as far from the run as the run's joints left a rigid one.
    Rigid,
}

/// [`simulated_bvh`] with the choice of how joints off a rigid rig are written.
pub fn simulated_bvh_with(capture: &Capture, prepared: &PreparedCapture, output: &RunOutput, joints: ExportJoints) -> Result<Bvh, ExportError> {
    if output.positions.is_empty() || output.poses.is_empty() {
        return Err(ExportError::NoPoses);
    }
    let finite = |k: usize| {
        output.positions[k].iter().all(|p| p.is_finite()) && output.poses[k].iter().all(|b| b.origin.is_finite() && b.rotation.is_finite())
    };
    if let Some(k) = (0..output.positions.len().min(output.poses.len())).find(|&k| !finite(k)) {
        return Err(ExportError::NotFinite { frame: output.frames.get(k).copied().unwrap_or(k) });
    }
    let sk = &capture.bvh.skeleton;
    let entries: Vec<usize> = sk.joint_indices().collect();
    if entries.len() != prepared.joint_count() || output.positions[0].len() != entries.len() {
        return Err(ExportError::Mismatch(format!("{} joints in the capture, {} in the run", entries.len(), output.positions[0].len())));
    }
    let mut joint_of_entry: Vec<Option<usize>> = vec![None; sk.len()];
    for (j, &e) in entries.iter().enumerate() {
        joint_of_entry[e] = Some(j);
    }
    let mut rules: Vec<Option<Translation>> = joint_of_entry
        .iter()
        .enumerate()
        .map(|(e, j)| {
            j.map(|j| {
                let joint = sk.joint(e);
                let has_position = joint.channels.iter().any(|c| c.is_position());
                if has_position && (joint.parent.is_none() || prepared.floating[j]) {
                    Translation::Moving
                } else {
                    Translation::Fixed(if has_position { prepared.bone_offset[j] } else { joint.offset })
                }
            })
        })
        .collect();
    let exporter = Exporter::new(capture, prepared, output, joint_of_entry);
    let tolerance = STRETCH_TOLERANCE_M / output.info.metres_per_unit;
    loop {
        let (bvh, off) = exporter.motion(&rules)?;
        // Joints the run moved off the rig get translation channels, until every joint is
        // where the run has it. Only the topmost of them each pass: a joint is often off only
        // because its parent is, and is within the tolerance once the parent is placed exactly.
        let over: Vec<bool> = (0..sk.len()).map(|e| matches!(rules[e], Some(Translation::Fixed(_))) && off[e] > tolerance).collect();
        let topmost: Vec<usize> = (0..sk.len()).filter(|&e| over[e] && !ancestors(sk, e).any(|a| over[a])).collect();
        if joints == ExportJoints::Rigid || topmost.is_empty() {
            return Ok(bvh);
        }
        for e in topmost {
            rules[e] = Some(Translation::Moving);
        }
    }
}

/// The entries above `e`, its parent first.
fn ancestors(sk: &Skeleton, e: usize) -> impl Iterator<Item = usize> + '_ {
    std::iter::successors(sk.joint(e).parent, |&p| sk.joint(p).parent)
}

/// Under [`ExportJoints::Exact`], a joint the export's rotations place farther than this from
/// where the run has it (metres: its body left the bone's length, its link opened, or a
/// rotation could not fit all of a joint's children) is written with translation channels.
pub const STRETCH_TOLERANCE_M: f64 = 5e-4;

/// What every pass of an export reads, prepared once: the run, the capture's kinematics, and
/// which bodies and bones each joint's rotation follows.
struct Exporter<'a> {
    capture: &'a Capture,
    prepared: &'a PreparedCapture,
    output: &'a RunOutput,
    kin: Kinematics<'a>,
    /// The run's joint index of each entry of the capture's skeleton (`None` for End Sites).
    joint_of_entry: Vec<Option<usize>>,
    /// Per joint, the bodies that start at it (their orientations are its rotation's prior).
    based: Vec<Vec<usize>>,
    /// Per joint, the child joints whose bones its rotation must aim (not zero-length, not
    /// floating). A child the export writes as moving is aimed at too: its own position is
    /// exact either way, and the rotation keeps its bone pointing at it, as an editor shows
    /// the rig.
    aimed: Vec<Vec<usize>>,
    /// Per skeleton entry, the axes of its rotation channels in file order.
    rotation_axes: Vec<Vec<Axis>>,
}

impl<'a> Exporter<'a> {
    /// The exporter of the run `output` on `prepared`, for `capture`'s skeleton.
    fn new(capture: &'a Capture, prepared: &'a PreparedCapture, output: &'a RunOutput, joint_of_entry: Vec<Option<usize>>) -> Self {
        let joints = prepared.joint_count();
        let mut based: Vec<Vec<usize>> = vec![Vec::new(); joints];
        for (b, pose) in output.poses[0].iter().enumerate() {
            if let Some(base) = pose.base {
                based[base].push(b);
            }
        }
        let mut aimed: Vec<Vec<usize>> = vec![Vec::new(); joints];
        for c in 0..joints {
            if let Some(p) = prepared.parent[c].filter(|_| !prepared.floating[c] && prepared.bone_offset[c].length_squared() > 0.0) {
                aimed[p].push(c);
            }
        }
        let rotation_axes =
            capture.bvh.skeleton.joints().iter().map(|j| j.channels.iter().filter(|c| c.is_rotation()).map(|c| c.axis()).collect()).collect();
        Exporter { capture, prepared, output, kin: capture.kinematics(), joint_of_entry, based, aimed, rotation_axes }
    }

    /// The export under `rules`, and how far each joint entry of the written file lands from
    /// the run's position for it at worst (file units; zero for End Sites).
    fn motion(&self, rules: &[Option<Translation>]) -> Result<(Bvh, Vec<f64>), ExportError> {
        let Exporter { capture, prepared, output, kin, joint_of_entry, based, aimed, rotation_axes } = self;
        let bvh = &capture.bvh;
        let sk = &bvh.skeleton;
        let new_sk = exported_skeleton(sk, rules)?;
        let rotation_values = |joint: &Joint, row: &[f64]| -> Vec<f64> {
            joint.channels.iter().zip(&row[joint.channel_columns()]).filter(|(c, _)| c.is_rotation()).map(|(_, v)| *v).collect()
        };
        let mut values: Vec<f64> = Vec::with_capacity((output.frames.len() + 1) * new_sk.channel_count());
        let mut locals: Vec<(DVec3, Vec<f64>)> = vec![(DVec3::ZERO, Vec::new()); sk.len()];
        let prepend_tpose = capture.tpose_dropped() && output.frames.first() == Some(&capture.first_frame);
        if prepend_tpose {
            // The capture's own T-pose frame, its translations read under the capture's rule.
            let row = bvh.motion.frame(0);
            for (e, joint) in sk.joints().iter().enumerate() {
                locals[e] = (kin.local_transform(e, row).0, rotation_values(joint, row));
            }
            exported_row(&new_sk, &locals, &mut values);
        }
        let mut world_rot = vec![DQuat::IDENTITY; sk.len()];
        let mut world_pos = vec![DVec3::ZERO; sk.len()];
        let mut off = vec![0.0f64; sk.len()];
        for (k, &frame) in output.frames.iter().enumerate() {
            let original = bvh.motion.frame(frame);
            let sim_pos = &output.positions[k];
            let poses = &output.poses[k];
            for (e, joint) in sk.joints().iter().enumerate() {
                let (parent_pos, parent_rot) = match joint.parent {
                    Some(p) => (world_pos[p], world_rot[p]),
                    None => (DVec3::ZERO, DQuat::IDENTITY),
                };
                let (Some(j), Some(rule)) = (joint_of_entry[e], rules[e]) else {
                    // End Sites: fixed offsets on their joint.
                    world_pos[e] = parent_pos + parent_rot * joint.offset;
                    world_rot[e] = parent_rot;
                    continue;
                };
                // Translation: the simulated position when the joint moves, else its constant one.
                let translation = match rule {
                    Translation::Moving => parent_rot.inverse() * (sim_pos[j] - parent_pos),
                    Translation::Fixed(t) => t,
                };
                let position = parent_pos + parent_rot * translation;
                let (_, r_orig) = kin.local_transform(e, original);
                let prior_bodies: Vec<DQuat> = based[j].iter().map(|&b| poses[b].rotation).collect();
                let prior = mean_rotation(&prior_bodies).unwrap_or(parent_rot * r_orig);
                let bones: Vec<(DVec3, DVec3)> = aimed[j].iter().map(|&c| (prepared.bone_offset[c], sim_pos[c] - position)).collect();
                let rotation = match bones.as_slice() {
                    [] => prior,
                    [(rest, target)] => swing(prior * *rest, *target) * prior,
                    many => kabsch(many).unwrap_or_else(|| swing(prior * many[0].0, many[0].1) * prior),
                };
                let local = (parent_rot.inverse() * rotation).normalize();
                let rot_axes = &rotation_axes[e];
                let angles = rotation_angles(rot_axes, local, &rotation_values(joint, original));
                // What a reader composes from the written angles (exactly `rotation` with three
                // rotation channels), so that children are placed from the same frame.
                let written = angles.iter().zip(rot_axes).fold(DQuat::IDENTITY, |q, (a, axis)| q * channel_rotation(Channel::Rotation(*axis), *a));
                world_pos[e] = position;
                world_rot[e] = (parent_rot * written).normalize();
                off[e] = off[e].max(position.distance(sim_pos[j]));
                locals[e] = (translation, angles);
            }
            exported_row(&new_sk, &locals, &mut values);
        }
        // Poses far beyond any figure's size (the fuzz target's 10¹⁴⁶-unit captures) can leave an
        // angle undefined: say so rather than write a `NaN` no reader parses.
        let channels = new_sk.channel_count().max(1);
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            // Row 0 is the file's own T-pose frame 0 when it is written back.
            let frame = match (i / channels).checked_sub(usize::from(prepend_tpose)) {
                None => 0,
                Some(row) => output.frames.get(row).copied().unwrap_or(capture.first_frame),
            };
            return Err(ExportError::NotFinite { frame });
        }
        let motion =
            Motion::new(bvh.motion.frame_time(), new_sk.channel_count(), values).ok_or_else(|| ExportError::Mismatch("channel count".into()))?;
        Ok((Bvh { skeleton: new_sk, motion }, off))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glam_euler_orders_compose_like_bvh_channels() {
        let (a, b, c) = (0.3, -0.7, 1.1);
        let bvh_style = DQuat::from_rotation_z(a) * DQuat::from_rotation_y(b) * DQuat::from_rotation_x(c);
        let v = DVec3::new(0.3, -1.2, 0.8);
        assert!((DQuat::from_euler(EulerRot::ZYX, a, b, c) * v).distance(bvh_style * v) < 1e-12);
        let back = bvh_style.to_euler(EulerRot::ZYX);
        assert!((back.0 - a).abs() < 1e-9 && (back.1 - b).abs() < 1e-9 && (back.2 - c).abs() < 1e-9);
    }

    #[test]
    fn kabsch_recovers_a_rotation() {
        let r = DQuat::from_euler(EulerRot::XYZ, 0.4, -0.2, 0.9);
        let rest = [DVec3::X, DVec3::new(0.0, 2.0, 0.5), DVec3::new(-1.0, 0.3, 0.2)];
        let pairs: Vec<_> = rest.iter().map(|&v| (v, r * v)).collect();
        let v = DVec3::new(0.3, -1.2, 0.8);
        assert!((kabsch(&pairs).unwrap() * v).distance(r * v) < 1e-9);
        assert!(kabsch(&[(DVec3::X, DVec3::Y), (DVec3::X * 2.0, DVec3::Y * 2.0)]).is_none());
    }

    #[test]
    fn angles_unwrap_towards_the_capture() {
        assert_eq!(unwrap_towards(-170.0, 185.0), 190.0);
        assert_eq!(unwrap_towards(10.0, -5.0), 10.0);
        let q = DQuat::from_rotation_z(0.5);
        let one = rotation_angles(&[Axis::Z], q, &[0.0]);
        assert!((one[0] - 0.5f64.to_degrees()).abs() < 1e-9);
    }
}
