//! What the capture asks of each body, frame by frame: the body targets (centre of mass,
//! velocity, velocity scale, orientation) the control laws track, and the window of three
//! frames of them (f−1, f, f+1) that one step from f to f+1 needs.

use crate::body_plan::{BodyPlan, BodyShape, BodySpec};
use crate::controller::{BodyTarget, MAX_STEP_ROTATION, StepTargets, step_angular_velocity};
use crate::prepared::PreparedCapture;
use crate::scaled_motion::ScaledMotion;
use crate::setup::RunSetup;
use crate::world::InitialBody;
use glam::{DQuat, DVec3, Quat, Vec3};

/// What the capture (or a live source) says about one frame, for every joint, in the file's
/// units and axes.
#[derive(Debug, Clone, Copy)]
pub struct JointFrame<'a> {
    /// World position of each joint.
    pub positions: &'a [DVec3],
    /// World orientation of each joint's frame; when absent, capsules aim along their bones
    /// (no twist).
    pub rotations: Option<&'a [DQuat]>,
    /// Velocity of each joint (units/s), e.g. from a central difference; when absent, taken
    /// from the previous frame by a backward difference.
    pub velocities: Option<&'a [DVec3]>,
}

/// Every body's targets at the frames around the step being taken: the one before (f−1),
/// the current one (f) and the next (f+1).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TargetWindow {
    /// `[f−1, f, f+1]`, oldest first.
    frames: [Vec<BodyTarget>; 3],
}

impl TargetWindow {
    /// A window for `bodies` bodies, every target at its default.
    pub(crate) fn new(bodies: usize) -> TargetWindow {
        TargetWindow { frames: std::array::from_fn(|_| vec![BodyTarget::default(); bodies]) }
    }

    /// The targets at frame f−1.
    pub(crate) fn prev(&self) -> &[BodyTarget] {
        &self.frames[0]
    }

    /// The targets at frame f.
    pub(crate) fn current(&self) -> &[BodyTarget] {
        &self.frames[1]
    }

    /// The targets at frame f+1.
    pub(crate) fn next(&self) -> &[BodyTarget] {
        &self.frames[2]
    }

    /// Body `i`'s targets for the step.
    pub(crate) fn step(&self, i: usize) -> StepTargets<'_> {
        StepTargets { prev: &self.frames[0][i], current: &self.frames[1][i], next: &self.frames[2][i] }
    }

    /// Moves the window one frame on once the step to f+1 is taken: f+1 becomes the current
    /// frame and f the one before. The buffer that held f−1 is reused as `next` without being
    /// cleared (no allocation per frame): it holds stale targets until [`Targets::push`]
    /// writes the following frame into it, for every body, before a step reads the window.
    pub(crate) fn shift(&mut self) {
        self.frames.rotate_left(1);
    }

    /// Gives frame f the central difference of the centre of mass over f−1 and f+1, when
    /// f+1 came without velocities (a live source, or the scaled pose): the backward
    /// difference it was given lags half a frame.
    fn centre_current_velocities(&mut self, dt: f64) {
        let two_dt = 2.0 * dt as f32;
        let [prev, current, next] = &mut self.frames;
        for ((c, p), n) in current.iter_mut().zip(prev.iter()).zip(next.iter()) {
            c.velocity = (n.com - p.com) / two_dt;
        }
    }

    /// The largest angle (radians) any capsule's target turns through from f to f+1 (a sphere's
    /// orientation is not tracked).
    pub(crate) fn largest_turn(&self, plan: &BodyPlan) -> f32 {
        plan.bodies
            .iter()
            .zip(self.current().iter().zip(self.next()))
            .filter(|(b, _)| b.tracks_orientation())
            .map(|(_, (c, n))| (n.rotation * c.rotation.inverse()).normalize().angle_between(Quat::IDENTITY))
            .fold(0.0f32, f32::max)
    }

    /// The largest acceleration of any body's target at frame f: the second difference of
    /// its centre of mass over f−1, f, f+1 (simulation units/s²).
    pub(crate) fn peak_acceleration(&self, dt: f64) -> f32 {
        let dt_squared = (dt * dt) as f32;
        self.prev()
            .iter()
            .zip(self.current().iter().zip(self.next()))
            .map(|(p, (c, n))| (n.com - 2.0 * c.com + p.com).length() / dt_squared)
            .fold(0.0f32, f32::max)
    }
}

/// The targets of a run: each joint frame turned into body targets as it arrives, kept in
/// the [`TargetWindow`] the next step reads.
#[derive(Debug)]
pub(crate) struct Targets {
    window: TargetWindow,
    /// Rest direction of each capsule in its body frame, and its first orientation, to aim
    /// capsules when a source gives no rotations.
    aim: Vec<(Vec3, Quat)>,
    /// Under `pd` with velocity scales: the capture's pose with scaled joint turning, which the
    /// targets then follow (see [`ScaledMotion`]).
    scaled: Option<ScaledPose>,
    /// Seconds per frame.
    dt: f64,
}

/// The scaled pose and the hierarchy its turning scales are gathered over.
#[derive(Debug)]
struct ScaledPose {
    motion: ScaledMotion,
    /// Each joint's parent.
    parent: Vec<Option<usize>>,
}

impl Targets {
    /// The targets at the pose `start` (file frame `frame`), with `before` the frame preceding
    /// it when known; without it, frame f−1 is extrapolated back at the starting velocity.
    pub(crate) fn new(
        rig: &PreparedCapture,
        setup: &RunSetup,
        plan: &BodyPlan,
        start: JointFrame<'_>,
        before: Option<JointFrame<'_>>,
        frame: usize,
    ) -> Targets {
        let aim: Vec<(Vec3, Quat)> = plan
            .bodies
            .iter()
            .map(|b| match (b.shape, b.base) {
                (BodyShape::Capsule { half, .. }, Some(base)) => {
                    (half.normalize_or_zero(), start.rotations.map_or(Quat::IDENTITY, |r| r[base].as_quat()))
                }
                _ => (Vec3::ZERO, Quat::IDENTITY),
            })
            .collect();
        let scaled = scales_turning(setup).then(|| {
            let parent = scaled_hierarchy(rig, setup);
            ScaledPose { motion: ScaledMotion::new(parent.clone()), parent }
        });
        let mut targets = Targets { window: TargetWindow::new(plan.bodies.len()), aim, scaled, dt: rig.frame_time };
        targets.start_at(setup, plan, start, before, frame);
        targets
    }

    /// Starts the targets again at the pose `start` (file frame `frame`), as [`Targets::new`]
    /// does without a frame before: after a cut, nothing from before it carries over (the
    /// scaled pose restarts from the capture's).
    pub(crate) fn restart(&mut self, setup: &RunSetup, plan: &BodyPlan, start: JointFrame<'_>, frame: usize) {
        self.start_at(setup, plan, start, None, frame);
    }

    /// Puts the window on the pose `start` (file frame `frame`) and the scaled pose, if it
    /// runs, on the capture's; frame f−1 is `before`, or without it extrapolated back at the
    /// starting velocity, without turning.
    fn start_at(&mut self, setup: &RunSetup, plan: &BodyPlan, start: JointFrame<'_>, before: Option<JointFrame<'_>>, frame: usize) {
        if let Some(ScaledPose { motion, parent }) = &mut self.scaled {
            *motion = ScaledMotion::new(parent.clone());
            if let Some(r) = start.rotations {
                motion.advance(start.positions, r, &vec![1.0; parent.len()]);
            }
        }
        let dt = self.dt;
        let targeting = Targeting { setup, plan, aim: &self.aim, dt, scale_velocities: self.scaled.is_none() };
        let [prev, current, _] = &mut self.window.frames;
        targeting.fill(&start, None, frame, current);
        match before {
            Some(b) => targeting.fill(&b, None, frame.saturating_sub(1), prev),
            None => {
                for (p, c) in prev.iter_mut().zip(current.iter()) {
                    *p = BodyTarget { com: c.com - c.velocity * dt as f32, ..*c };
                }
            }
        }
    }

    /// The targets around the coming step.
    pub(crate) fn window(&self) -> &TargetWindow {
        &self.window
    }

    /// Each body's starting state: on its current target, moving at its scaled target velocity
    /// and turning from the frame before to the current one.
    pub(crate) fn initial_bodies(&self) -> Vec<InitialBody> {
        let dt = self.dt as f32;
        self.window
            .current()
            .iter()
            .zip(self.window.prev())
            .map(|(c, p)| InitialBody {
                com: c.com,
                rotation: c.rotation,
                velocity: c.scaled_velocity(),
                angular_velocity: step_angular_velocity(p.rotation, c.rotation, dt),
            })
            .collect()
    }

    /// Takes the joint frame `next` (file frame `frame`) as the window's f+1, through the
    /// scaled pose when it runs; when that frame gives no velocities, frame f gets its central
    /// difference now that f+1 is known.
    pub(crate) fn push(&mut self, setup: &RunSetup, plan: &BodyPlan, next: JointFrame<'_>, frame: usize) {
        let (aim, dt) = (&self.aim, self.dt);
        let [_, current, out] = &mut self.window.frames;
        let has_velocities = match (next.rotations, &mut self.scaled) {
            (Some(rotations), Some(ScaledPose { motion, parent })) => {
                motion.advance(next.positions, rotations, &turning_scales(setup, parent, frame));
                let scaled = JointFrame { positions: &motion.positions, rotations: Some(&motion.rotations), velocities: None };
                // Unlike the starting frame's, these targets also keep the `Kvc·Kv` velocity scale
                // on top of the scaled pose, as they always have: every figure was measured so.
                Targeting { setup, plan, aim, dt, scale_velocities: true }.fill(&scaled, Some(current), frame, out);
                false
            }
            (_, scaled) => {
                let scale_velocities = scaled.is_none();
                Targeting { setup, plan, aim, dt, scale_velocities }.fill(&next, Some(current), frame, out);
                next.velocities.is_some()
            }
        };
        if !has_velocities {
            self.window.centre_current_velocities(dt);
        }
    }

    /// See [`TargetWindow::shift`].
    pub(crate) fn shift(&mut self) {
        self.window.shift();
    }
}

/// What turning joint frames into body targets needs.
struct Targeting<'a> {
    setup: &'a RunSetup,
    plan: &'a BodyPlan,
    aim: &'a [(Vec3, Quat)],
    dt: f64,
    /// Scale target velocities by `Kvc·Kv` (the paper's Eq. 3); off when the pose itself is
    /// scaled.
    scale_velocities: bool,
}

impl Targeting<'_> {
    /// Body targets for a joint frame at file frame `frame`; `previous` gives the frame before,
    /// for backward-difference velocities when the source has none.
    fn fill(&self, f: &JointFrame<'_>, previous: Option<&[BodyTarget]>, frame: usize, out: &mut [BodyTarget]) {
        let space = &self.setup.space;
        let kvc = self.setup.params.kvc;
        for (i, b) in self.plan.bodies.iter().enumerate() {
            let com = space.to_sim(com_blend(b, f.positions));
            let raw_velocity = match f.velocities {
                Some(v) => space.vector_to_sim(com_blend(b, v)),
                None => previous.map_or(Vec3::ZERO, |p| (com - p[i].com) / self.dt as f32),
            };
            let scale = if self.scale_velocities { (kvc * self.setup.kv(b.joint, frame)) as f32 } else { 1.0 };
            let rotation = match (f.rotations, b.base) {
                (Some(r), Some(a)) => r[a].as_quat(),
                (Some(r), None) => r[b.joint].as_quat(),
                (None, Some(a)) => {
                    let (rest, q0) = self.aim[i];
                    let dir = (f.positions[b.joint] - f.positions[a]).as_vec3().normalize_or_zero();
                    Quat::from_rotation_arc((q0 * rest).normalize_or_zero(), dir) * q0
                }
                (None, None) => Quat::IDENTITY,
            };
            let rotation = match (previous, b.shape) {
                (Some(p), BodyShape::Capsule { half, .. }) => without_twist_flip(p[i].rotation, rotation, half),
                _ => rotation,
            };
            out[i] = BodyTarget { com, velocity: raw_velocity, scale, rotation };
        }
    }
}

/// Body `b`'s centre of mass (or its velocity) blended from its joints' `values`: the base and
/// the bone ends, weighted by where the body's mass lies.
fn com_blend(b: &BodySpec, values: &[DVec3]) -> DVec3 {
    let base = b.base.unwrap_or(b.joint);
    let along = values[base] * b.base_weight() + values[b.joint] * b.tip_weight();
    b.branches.iter().fold(along, |sum, br| sum + values[br.joint] * b.branch_weight(br))
}

/// The hierarchy the scaled pose turns over: the capture's, with a ground-level mover root's
/// carrier made a root of its own (it is the figure's root: a scale on it turns and translates
/// the figure, as a scale on a capture's root does).
fn scaled_hierarchy(rig: &PreparedCapture, setup: &RunSetup) -> Vec<Option<usize>> {
    let mut parent = rig.parent.clone();
    if let Some(carrier) = setup.mover_carrier {
        parent[carrier] = None;
    }
    parent
}

/// True when the `pd` (or `torque`) law runs with velocity scales, which it applies to the pose.
fn scales_turning(setup: &RunSetup) -> bool {
    setup.params.controller.tracks_pose() && (setup.params.kvc != 1.0 || setup.scales.iter().any(|s| s.kv != 1.0))
}

/// The turning scale of every joint at file frame `frame`: `Kvc` times the `Kv` of every
/// scaled body whose bone starts at the joint (a scaled root's own translation).
fn turning_scales(setup: &RunSetup, parent: &[Option<usize>], frame: usize) -> Vec<f64> {
    let mut s = vec![setup.params.kvc; parent.len()];
    for scale in setup.scales.iter().filter(|sc| sc.frames.contains(&frame)) {
        s[parent[scale.joint].unwrap_or(scale.joint)] *= scale.kv;
    }
    s
}

/// A capsule's target orientation at the next frame, without a twist flip: when the capture
/// turns the bone's frame by more than [`MAX_STEP_ROTATION`] in one frame (CMU's finger bases
/// flip their twist by ~180°), only the swing that moves the bone's direction is kept and the
/// twist carries over from `previous`. The bone's direction, and so every reference point,
/// is unchanged.
fn without_twist_flip(previous: Quat, next: Quat, axis: Vec3) -> Quat {
    let step = next * previous.inverse();
    let angle = step.normalize().angle_between(Quat::IDENTITY);
    if angle <= MAX_STEP_ROTATION || axis.length_squared() == 0.0 {
        return next;
    }
    let axis = axis.normalize();
    (Quat::from_rotation_arc(previous * axis, next * axis) * previous).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f32) -> BodyTarget {
        BodyTarget { com: Vec3::new(x, 0.0, 0.0), velocity: Vec3::ZERO, scale: 1.0, rotation: Quat::IDENTITY }
    }

    fn window(prev: f32, current: f32, next: f32) -> TargetWindow {
        TargetWindow { frames: [vec![at(prev)], vec![at(current)], vec![at(next)]] }
    }

    #[test]
    fn shift_moves_every_frame_one_back() {
        let mut w = window(1.0, 2.0, 3.0);
        w.shift();
        assert_eq!((w.prev()[0].com.x, w.current()[0].com.x), (2.0, 3.0));
        // The buffer left free is the one that held f−1, waiting to be overwritten.
        assert_eq!(w.next()[0].com.x, 1.0);
    }

    #[test]
    fn live_velocities_are_the_central_difference() {
        let mut w = window(1.0, 2.0, 4.0);
        w.centre_current_velocities(0.5);
        assert_eq!(w.current()[0].velocity, Vec3::new(3.0, 0.0, 0.0));
        assert_eq!(w.prev()[0].velocity, Vec3::ZERO);
    }

    #[test]
    fn peak_acceleration_is_the_second_difference() {
        // Uniform motion does not accelerate; 1, 2, 4 over 0.5 s frames is (4 − 4 + 1)/0.25.
        assert_eq!(window(1.0, 2.0, 3.0).peak_acceleration(0.5), 0.0);
        assert_eq!(window(1.0, 2.0, 4.0).peak_acceleration(0.5), 4.0);
    }

    #[test]
    fn a_twist_flip_keeps_only_the_swing() {
        let axis = Vec3::Y;
        let previous = Quat::IDENTITY;
        let flipped = Quat::from_rotation_y(3.0);
        let kept = without_twist_flip(previous, flipped, axis);
        // The bone's direction is the same either way; the twist about it stays where it was.
        assert!((kept * axis - flipped * axis).length() < 1e-6);
        assert!(kept.angle_between(previous) < 1e-6);
        let small = Quat::from_rotation_y(0.5);
        assert_eq!(without_twist_flip(previous, small, axis), small);
    }
}
