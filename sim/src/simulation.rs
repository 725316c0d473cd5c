//! The frame-by-frame simulation a game loop (or [`crate::run`]) drives. Each step takes the
//! next frame's targets ([`crate::targets`]), plans its substeps ([`crate::step_plan`]), asks
//! the control law for each body's force and torque, steps the world and measures the error.

use crate::body_plan::{BodyPlan, BodyShape};
use crate::config::SimConfig;
use crate::controller::{BodyState, BodyTarget, Controller};
use crate::metrics::{ErrorTracker, Metrics};
use crate::physics_metrics::{PlausibilityTracker, WrenchTracker};
use crate::prepared::PreparedCapture;
use crate::setup::{ConfigError, RunSetup};
use crate::step_plan::{StepPlan, StepRule};
use crate::targets::Targets;
use crate::torque::TorqueLaw;
use crate::torque::newton_euler::BodyNeed;
use crate::world::SkeletonWorld;
use glam::{DQuat, DVec3, Vec3};

/// Re-exported: a step takes one (`crate::simulation::JointFrame` stays the path run.rs uses).
pub use crate::targets::JointFrame;

/// The root is taken to have fallen when it is this far (m) from its target; the run stops.
pub const FALL_DISTANCE: f64 = 0.5;

/// What one frame's physics was, besides the error.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FramePhysics {
    /// The ground's reaction force on the figure (simulation units: N in metres).
    pub ground_force: DVec3,
    /// The external force the controller applied, summed over bodies.
    pub external_force: DVec3,
    /// The external torque the controller applied, about the figure's centre of mass.
    pub external_torque: DVec3,
    /// Per joint, the summed magnitude of the torques of the links at it (N·m).
    pub joint_torques: Vec<f64>,
}

/// A body is taken to have flown apart when its reference point is this many figure heights
/// from where the capture puts it…
pub const DIVERGENCE_HEIGHTS: f64 = 5.0;

/// …or when it moves faster than this many figure heights per second (68 m/s for a 1.7 m
/// figure; no body part comes near it, and Rapier's own velocity clamp would otherwise hide
/// an exploding oscillation inside the distance bound).
pub const DIVERGENCE_SPEED_HEIGHTS: f64 = 40.0;

/// A body's simulated pose at one frame, in the file's units and axes.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyPose {
    /// The joint this body belongs to.
    pub joint: usize,
    /// The joint the capsule starts from (`None` for spheres).
    pub base: Option<usize>,
    /// The body's origin (capsule midpoint or sphere centre).
    pub origin: DVec3,
    /// Orientation (the frame of the capsule's base joint).
    pub rotation: DQuat,
    /// For a capsule, the half-bone vector in the body frame (file units); zero for a sphere.
    pub half: DVec3,
    /// Radius (file units).
    pub radius: f64,
    /// A compound's further bones: each one's end joint and that joint's point in the body
    /// frame (file units); the bone starts at `-half` (a sphere's centre, where `half` is
    /// zero). Empty for most bodies.
    pub branches: Vec<(usize, DVec3)>,
}

/// The simulation stopped: bodies flew apart or a value became non-finite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the simulation diverged at frame {frame}")]
pub struct Diverged {
    /// File frame number.
    pub frame: usize,
}

/// What one step measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// File frame number reached.
    pub frame: usize,
    /// Mean squared error over joints at this frame (BVH units²).
    pub mean_sq_err: f64,
    /// True once the root has been more than [`FALL_DISTANCE`] from its target.
    pub fell: bool,
}

/// A controlled physical copy of a capture, advanced one frame at a time.
///
/// It is `Send` and holds no global state; several can run on different threads.
///
/// ```
/// use mocapsim_bvh::{Capture, CaptureOptions};
/// use mocapsim_sim::{JointFrame, PreparedCapture, SimConfig, Simulation};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
/// let capture = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
/// let config = SimConfig::default();
/// let frame = |k: usize| JointFrame { positions: capture.positions(k), rotations: Some(capture.rotations(k)), velocities: None };
/// let mut sim = Simulation::new(&capture, &config, frame(0)).unwrap();
/// for k in 1..20 {
///     // A game loop would feed live targets here.
///     let report = sim.step(frame(k)).unwrap();
///     assert!(report.mean_sq_err < 1.0);
/// }
/// let feet = sim.reference_points(); // simulated joint positions, file units
/// assert_eq!(feet.len(), capture.joint_count());
/// ```
#[derive(Debug)]
pub struct Simulation {
    setup: RunSetup,
    plan: BodyPlan,
    controller: Controller,
    world: SkeletonWorld,
    names: Vec<String>,
    dt: f64,
    frame: usize,
    /// What the capture asks of each body around the coming step.
    targets: Targets,
    /// How each frame's substeps and solver sweeps are chosen.
    step_rule: StepRule,
    tracker: ErrorTracker,
    sq_errors: Vec<f64>,
    diverged: Option<usize>,
    substeps_used: u64,
    /// The `torque` law, when it runs.
    torque: Option<TorqueLaw>,
    /// External wrench, ground and joint torque statistics.
    wrench: WrenchTracker,
    /// Penetration, floating and skating (with a ground).
    plausibility: Option<PlausibilityTracker>,
    /// The last frame's physics.
    physics: FramePhysics,
    /// File frame where the root fell, if it did.
    fell: Option<usize>,
    /// Total mass of the bodies (simulation units).
    total_mass: f64,
    /// Under `torque`, each link's feed-forward torque in the last step (its motors' feedback
    /// comes on top, read back from the engine).
    last_link_torques: Vec<DVec3>,
    /// Under `torque`, whether each link's feed-forward torque was cut to its limit last step.
    last_limited: Vec<bool>,
    /// File frames where the bodies were put back on the target ([`Simulation::restart_at`]).
    cuts: Vec<usize>,
    /// A ground-level mover root's offset from the joint carrying it in the latest capture
    /// frame (file units; zero without one): where it is measured from its carrier's point.
    mover_offset: DVec3,
}

impl Simulation {
    /// Builds the bodies for `rig` at the pose `start` (file frame `rig.first_frame` unless
    /// `config.frames` says otherwise).
    pub fn new(rig: &PreparedCapture, config: &SimConfig, start: JointFrame<'_>) -> Result<Simulation, ConfigError> {
        let setup = RunSetup::new(config, rig)?;
        let frame = rig.first_frame + setup.frames.start;
        Simulation::from_setup(rig, setup, start, None, frame)
    }

    /// Builds from a validated setup; `before` is the frame preceding `start`, when known.
    pub(crate) fn from_setup(
        rig: &PreparedCapture,
        setup: RunSetup,
        start: JointFrame<'_>,
        before: Option<JointFrame<'_>>,
        frame: usize,
    ) -> Result<Simulation, ConfigError> {
        let plan = BodyPlan::new(rig, &setup)?;
        let dt = rig.frame_time;
        let gravity = -setup.space.up_vector() * setup.gravity as f32;
        let controller = Controller::new(setup.params, gravity, dt as f32);
        let targets = Targets::new(rig, &setup, &plan, start, before, frame);
        let world = SkeletonWorld::new(&plan, &setup, &targets.initial_bodies(), dt as f32, controller.turns_bodies());
        let total_mass: f64 = (0..world.body_count()).map(|i| f64::from(world.mass(i))).sum();
        // A start no body can take (a capture's values beyond f32 in simulation units) is a
        // divergence at the first frame, not a run of non-finite numbers.
        let starts_finite = targets
            .initial_bodies()
            .iter()
            .all(|b| b.com.is_finite() && b.rotation.is_finite() && b.velocity.is_finite() && b.angular_velocity.is_finite());
        let torque = setup.torque.as_ref().map(|_| TorqueLaw::new(&plan, &setup, total_mass));
        let wrench = WrenchTracker::new(total_mass * setup.gravity, setup.figure_height, rig.joint_count(), torque.is_some());
        let plausibility = setup.ground.map(|g| {
            let joints = setup.figure_joints();
            let feet = PlausibilityTracker::foot_joints(setup.frames.clone().map(|k| rig.positions(k)), &g.floor, joints, setup.metres_per_unit);
            PlausibilityTracker::new(g.floor, joints, feet, setup.metres_per_unit)
        });
        Ok(Simulation {
            torque,
            wrench,
            plausibility,
            physics: FramePhysics { joint_torques: vec![0.0; rig.joint_count()], ..FramePhysics::default() },
            fell: None,
            total_mass,
            last_link_torques: Vec::new(),
            last_limited: Vec::new(),
            cuts: Vec::new(),
            // The capture's own frame (`start` may be smoothed targets).
            mover_offset: mover_offset(&setup, rig.positions(setup.frames.start)),
            world,
            controller,
            names: rig.names.clone(),
            dt,
            frame,
            targets,
            step_rule: StepRule::new(&setup, dt),
            tracker: ErrorTracker::new(rig.joint_count(), setup.metres_per_unit * 1000.0).counting_from(setup.figure_joints().first()),
            sq_errors: vec![0.0; rig.joint_count()],
            diverged: (!starts_finite).then_some(frame),
            substeps_used: 0,
            setup,
            plan,
        })
    }

    /// Advances one frame towards `next`, the capture's pose at the following frame, and
    /// measures the error against it.
    pub fn step(&mut self, next: JointFrame<'_>) -> Result<StepReport, Diverged> {
        self.step_towards(next, next.positions)
    }

    /// Advances one frame towards the targets `next` and measures the error against `truth`
    /// (the capture's joint positions at that frame, when the targets were cleaned of a glitch).
    pub fn step_towards(&mut self, next: JointFrame<'_>, truth: &[DVec3]) -> Result<StepReport, Diverged> {
        if let Some(frame) = self.diverged {
            return Err(Diverged { frame });
        }
        let frame = self.frame + 1;
        self.targets.push(&self.setup, &self.plan, next, frame);
        let window = self.targets.window();
        let plan = self.step_rule.plan(window.largest_turn(&self.plan), window.peak_acceleration(self.dt));
        self.substeps_used += plan.substeps as u64;
        let k = plan.substeps as u32;
        let controls = if self.torque.is_some() { self.torque_controls(k) } else { self.tracking_controls(k) };
        self.apply_and_step(&controls, plan);
        if self.torque.is_some() {
            self.record_joint_torques();
        }
        self.frame = frame;
        self.targets.shift();
        self.measure(truth, true)
    }

    /// Moves to the next frame by putting every body back on its target `at` (at its target
    /// velocity) instead of stepping towards it, and measures the error against `truth`. For a
    /// cut in the capture ([`crate::cuts`]): a jump no body can follow, which a step would turn
    /// into a divergence or torn joints. The frame is listed in the metrics' `cuts`; its link
    /// gaps and foot slide are left out of them.
    pub fn restart_at(&mut self, at: JointFrame<'_>, truth: &[DVec3]) -> Result<StepReport, Diverged> {
        if let Some(frame) = self.diverged {
            return Err(Diverged { frame });
        }
        let frame = self.frame + 1;
        self.targets.restart(&self.setup, &self.plan, at, frame);
        self.world.place(&self.plan, &self.targets.initial_bodies());
        self.frame = frame;
        self.cuts.push(frame);
        if let Some(p) = &mut self.plausibility {
            p.cut();
        }
        self.physics.ground_force = DVec3::ZERO;
        self.physics.external_force = DVec3::ZERO;
        self.physics.external_torque = DVec3::ZERO;
        self.physics.joint_torques.iter_mut().for_each(|t| *t = 0.0);
        self.measure(truth, false)
    }

    /// Gives each body its control, steps the world as `plan` says, and records the external
    /// wrench and the ground's reaction over the step.
    fn apply_and_step(&mut self, controls: &[(Vec3, Vec3)], plan: StepPlan) {
        let (momentum_before, com) = self.momentum_and_com();
        let (mut ext_force, mut ext_torque) = (DVec3::ZERO, DVec3::ZERO);
        for (i, (force, torque)) in controls.iter().enumerate() {
            self.world.set_control(i, *force, *torque);
            let x = self.world.state(i).com.as_dvec3();
            ext_force += force.as_dvec3();
            ext_torque += torque.as_dvec3() + (x - com).cross(force.as_dvec3());
        }
        self.world.step(plan.substeps, plan.demanding);
        let (momentum_after, _) = self.momentum_and_com();
        let gravity = -self.setup.space.up_vector().as_dvec3() * self.setup.gravity;
        let ground = (momentum_after - momentum_before) / self.dt - gravity * self.total_mass - ext_force;
        let normal = self.setup.ground.map_or(self.setup.space.up_vector(), |g| g.normal).as_dvec3();
        self.wrench.push_frame(ext_force, ext_torque, ground, normal);
        self.physics.ground_force = ground;
        self.physics.external_force = ext_force;
        self.physics.external_torque = ext_torque;
    }

    /// The `pd` and `paper` laws: a force and torque on each body towards its own target.
    fn tracking_controls(&self, k: u32) -> Vec<(Vec3, Vec3)> {
        self.plan
            .bodies
            .iter()
            .enumerate()
            .map(|(i, body)| {
                if !body.controlled {
                    return (Vec3::ZERO, Vec3::ZERO);
                }
                let state = self.world.state(i);
                let t = self.targets.window().step(i);
                let force = self.controller.force(self.world.mass(i), &state, t, k);
                let torque = if body.tracks_orientation() {
                    self.world.inertia_times(i, self.controller.angular_acceleration(&state, t, k))
                } else {
                    Vec3::ZERO
                };
                (force, torque)
            })
            .collect()
    }

    /// The `torque` law: what each body needs (the `pd` accelerations), split between the
    /// ground and the root, turned into link torques (see [`crate::torque`]).
    fn torque_controls(&mut self, k: u32) -> Vec<(Vec3, Vec3)> {
        let Some(law) = self.torque.as_ref() else { return Vec::new() };
        let gravity = -self.setup.space.up_vector() * self.setup.gravity as f32;
        let window = self.targets.window();
        // Each body's feed-forward angular acceleration and target angular velocity, once.
        let feed_forward: Vec<(Vec3, Vec3)> = (0..self.plan.bodies.len()).map(|i| self.controller.angular_feed_forward(window.step(i), k)).collect();
        let needs: Vec<BodyNeed> = self
            .plan
            .bodies
            .iter()
            .enumerate()
            .map(|(i, body)| {
                let state = self.world.state(i);
                let mass = self.world.mass(i);
                if !body.controlled {
                    // A limp body needs what holds it against gravity; its link applies no torque.
                    return BodyNeed { com: state.com.as_dvec3(), force: (-mass * gravity).as_dvec3(), torque: DVec3::ZERO };
                }
                let t = window.step(i);
                let force = self.controller.force(mass, &state, t, k);
                // A link's motor carries the orientation feedback; a root has none, so its
                // own law turns it.
                let alpha = if self.plan.root_body() == Some(i) || body.base.is_none() {
                    self.controller.angular_acceleration(&state, t, k)
                } else {
                    feed_forward[i].0
                };
                let w = state.angular_velocity;
                let torque = self.world.inertia_times(i, alpha) + w.cross(self.world.inertia_times(i, w));
                BodyNeed { com: state.com.as_dvec3(), force: force.as_dvec3(), torque: torque.as_dvec3() }
            })
            .collect();
        let link_points: Vec<DVec3> = (0..self.world.link_count()).map(|l| self.world.link_point(l).as_dvec3()).collect();
        let poses: Vec<(DVec3, DQuat)> = (0..self.world.body_count())
            .map(|i| {
                let p = self.world.pose(i);
                (p.translation.as_dvec3(), p.rotation.as_dquat())
            })
            .collect();
        for (l, link) in self.plan.links.iter().enumerate() {
            let (p, c) = (link.parent, link.child);
            let relative = (window.next()[p].rotation.inverse() * window.next()[c].rotation).normalize();
            self.world.set_link_target(l, relative, feed_forward[c].1 - feed_forward[p].1);
        }
        let target_pose = |t: &[BodyTarget], i: usize| {
            let q = t[i].rotation.as_dquat();
            (t[i].com.as_dvec3() - q * self.plan.bodies[i].local_com().as_dvec3(), q)
        };
        let now: Vec<(DVec3, DQuat)> = (0..poses.len()).map(|i| target_pose(window.current(), i)).collect();
        let ahead: Vec<(DVec3, DQuat)> = (0..poses.len()).map(|i| target_pose(window.next(), i)).collect();
        let contacts = law.contact_points(&self.plan, &poses, &now, &ahead, self.dt);
        let step = law.step(&needs, &link_points, &contacts);
        // A limited link's motors get what its feed-forward leaves of the limit, so that the
        // two together stay within it; it is shared over their axes as they pulled last step.
        for (l, torque) in step.link_torques.iter().enumerate() {
            if let Some(limit) = law.link_limit(l) {
                let towards = self.world.link_motor_torque(l);
                self.world.set_link_motor_cap(l, (limit - torque.length()).max(0.0) as f32, towards);
            }
        }
        let controls = step.controls.iter().map(|(f, t)| (f.as_vec3(), t.as_vec3())).collect();
        self.last_link_torques = step.link_torques;
        self.last_limited = step.limited;
        controls
    }

    /// Under `torque`, after a step: each link's whole torque on its child (the feed-forward
    /// pair plus its motors' feedback, read back from the engine) into the joint torque
    /// metrics and the frame's physics, and whether it met its limit.
    fn record_joint_torques(&mut self) {
        self.physics.joint_torques.iter_mut().for_each(|t| *t = 0.0);
        for (l, link) in self.plan.links.iter().enumerate() {
            let total = (self.last_link_torques[l] + self.world.link_motor_torque(l).as_dvec3()).length();
            // A diverging step's motors can come back non-finite: the run stops there, and
            // the metrics keep the torques before it.
            if !total.is_finite() {
                continue;
            }
            let limited = self.last_limited[l] || self.world.link_motor_saturated(l);
            self.wrench.push_joint_torque(link.joint, total, limited);
            self.physics.joint_torques[link.joint] += total;
        }
    }

    /// The figure's linear momentum and centre of mass (simulation units).
    fn momentum_and_com(&self) -> (DVec3, DVec3) {
        let (mut p, mut mx) = (DVec3::ZERO, DVec3::ZERO);
        for i in 0..self.world.body_count() {
            let s = self.world.state(i);
            let m = f64::from(self.world.mass(i));
            p += s.velocity.as_dvec3() * m;
            mx += s.com.as_dvec3() * m;
        }
        (p, mx / self.total_mass.max(f64::MIN_POSITIVE))
    }

    /// Records the error against `positions` and checks for divergence; the link gaps count in
    /// the metrics when `count_gaps` (not at a cut, where the bodies were just placed).
    fn measure(&mut self, positions: &[DVec3], count_gaps: bool) -> Result<StepReport, Diverged> {
        let space = self.setup.space;
        let limit = (DIVERGENCE_HEIGHTS * self.setup.figure_height / space.scale).powi(2);
        let speed_limit = (DIVERGENCE_SPEED_HEIGHTS * self.setup.figure_height) as f32;
        let mut ok = (0..self.world.body_count()).all(|i| {
            let s = self.world.state(i);
            s.velocity.is_finite() && s.velocity.length() < speed_limit && s.angular_velocity.is_finite()
        });
        self.mover_offset = mover_offset(&self.setup, positions);
        let simulated = self.reference_points();
        for (j, &p) in simulated.iter().enumerate() {
            let e2 = p.distance_squared(positions[j]);
            ok &= e2.is_finite() && e2 < limit;
            self.sq_errors[j] = e2;
        }
        for k in 0..self.world.link_count() {
            let gap = f64::from(self.world.link_gap(k)) / space.scale;
            ok &= gap.is_finite();
            if count_gaps {
                self.tracker.push_gap(gap);
            }
        }
        if !ok {
            self.diverged = Some(self.frame);
            return Err(Diverged { frame: self.frame });
        }
        self.tracker.push_frame(self.frame, &self.sq_errors);
        if let Some(p) = &mut self.plausibility {
            p.push(&simulated, positions);
        }
        let root_off = self.sq_errors.get(self.plan.root_joint).map_or(0.0, |e| e.sqrt() * self.setup.metres_per_unit);
        if self.fell.is_none() && root_off > FALL_DISTANCE {
            self.fell = Some(self.frame);
        }
        Ok(StepReport { frame: self.frame, mean_sq_err: self.tracker.last_frame_mean(), fell: self.fell.is_some() })
    }

    /// Physics substeps taken so far, over all frames.
    pub fn substeps_used(&self) -> u64 {
        self.substeps_used
    }

    /// The current distance between the two anchors of each link, file units.
    pub fn link_gaps(&self) -> Vec<f64> {
        (0..self.world.link_count()).map(|k| f64::from(self.world.link_gap(k)) / self.setup.space.scale).collect()
    }

    /// The file frame number of the current state.
    pub fn frame(&self) -> usize {
        self.frame
    }

    /// The latest squared error of each joint (BVH units²).
    pub fn sq_errors(&self) -> &[f64] {
        &self.sq_errors
    }

    /// Each joint's simulated position (its reference point), file units and axes.
    pub fn reference_points(&self) -> Vec<DVec3> {
        let mut points: Vec<DVec3> = self.plan.reference.iter().map(|r| self.setup.space.to_file(self.world.pose(r.body) * r.local)).collect();
        if self.setup.mover_carrier.is_some() {
            points[0] += self.mover_offset;
        }
        points
    }

    /// Every body's pose, file units and axes.
    pub fn body_poses(&self) -> Vec<BodyPose> {
        let space = self.setup.space;
        self.plan
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let pose = self.world.pose(i);
                let (half, radius) = match b.shape {
                    BodyShape::Capsule { half, radius } => (half.as_dvec3() / space.scale, radius),
                    BodyShape::Sphere { radius } => (DVec3::ZERO, radius),
                };
                BodyPose {
                    joint: b.joint,
                    base: b.base,
                    origin: space.to_file(pose.translation),
                    rotation: pose.rotation.as_dquat(),
                    half,
                    radius: f64::from(radius) / space.scale,
                    branches: b.branches.iter().map(|br| (br.joint, br.end.as_dvec3() / space.scale)).collect(),
                }
            })
            .collect()
    }

    /// The bodies' linear and angular momentum (simulation units), for force recording.
    pub fn momenta(&self) -> Vec<(Vec3, Vec3)> {
        (0..self.world.body_count())
            .map(|i| {
                let s: BodyState = self.world.state(i);
                (s.velocity * self.world.mass(i), self.world.inertia_times(i, s.angular_velocity))
            })
            .collect()
    }

    /// The plan of bodies and links.
    pub fn plan(&self) -> &BodyPlan {
        &self.plan
    }

    /// The validated setup.
    pub fn setup(&self) -> &RunSetup {
        &self.setup
    }

    /// The sum over the frames measured so far of each frame's mean squared error over the
    /// figure's joints (see [`ErrorTracker::summed_frame_means`]).
    pub fn summed_frame_means(&self) -> f64 {
        self.tracker.summed_frame_means()
    }

    /// The metrics so far.
    pub fn metrics(&self, wall_seconds: f64) -> Metrics {
        let mut m = self.tracker.finish(&self.names, self.dt, !self.plan.links.is_empty(), self.diverged, wall_seconds);
        m.fell_at_frame = self.fell;
        m.cuts.clone_from(&self.cuts);
        (m.external_wrench, m.contact) = self.wrench.finish();
        m.plausibility = self.plausibility.as_ref().map(PlausibilityTracker::finish);
        for (j, jm) in m.joints.iter_mut().enumerate() {
            (jm.torque_rms_nm, jm.torque_peak_nm, jm.torque_limited_frames) = self.wrench.joint(j);
        }
        m
    }

    /// What the last frame's physics was: ground reaction, external wrench, joint torques.
    pub fn frame_physics(&self) -> &FramePhysics {
        &self.physics
    }

    /// The file frames where the bodies were put back on the target, in order.
    pub fn cuts(&self) -> &[usize] {
        &self.cuts
    }

    /// The file frame where the root fell (see [`FALL_DISTANCE`]), if it did.
    pub fn fell_at(&self) -> Option<usize> {
        self.fell
    }

    /// The force and torque each body received in the last step, read back from the engine
    /// (simulation units). Under `torque` only a root has a force; every other body's torque
    /// is the sum of its links' equal and opposite pairs (see [`Simulation::link_torques`]).
    pub fn applied_controls(&self) -> Vec<(Vec3, Vec3)> {
        (0..self.world.body_count()).map(|i| self.world.control(i)).collect()
    }

    /// Under `torque`, the feed-forward torque each link applied to its child in the last step
    /// as an equal and opposite pair of body torques (its parent got the opposite; the link's
    /// motors added their feedback inside the engine's joint solve); empty for the other laws.
    pub fn link_torques(&self) -> &[DVec3] {
        &self.last_link_torques
    }

    /// The figure's total linear momentum and its angular momentum about the simulation
    /// origin (simulation units).
    pub fn total_momentum(&self) -> (DVec3, DVec3) {
        let (mut p, mut l) = (DVec3::ZERO, DVec3::ZERO);
        for i in 0..self.world.body_count() {
            let s = self.world.state(i);
            let m = f64::from(self.world.mass(i));
            let linear = s.velocity.as_dvec3() * m;
            p += linear;
            l += s.com.as_dvec3().cross(linear) + self.world.current_inertia_times(i, s.angular_velocity).as_dvec3();
        }
        (p, l)
    }

    /// Total mass of the bodies (kg when simulating in metres).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }
}

/// A ground-level mover root's offset from the joint carrying it in the capture frame
/// `positions` (zero when the root is a body part).
fn mover_offset(setup: &RunSetup, positions: &[DVec3]) -> DVec3 {
    setup.mover_carrier.map_or(DVec3::ZERO, |c| positions[0] - positions[c])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BodyModel, ControllerKind};
    use mocapsim_bvh::{Capture, CaptureOptions};

    /// The torque a leaf body's link applies is what turns it: with no gravity or ground, the
    /// body's angular momentum about its link's anchor changes only by that torque (the link's
    /// constraint force acts at the anchor), `τ = dL_A/dt + v_A × p`. The feed-forward pair
    /// alone misses the motors' feedback; with the motors' torque read back from the engine
    /// the two agree.
    #[test]
    fn a_leaf_link_torque_is_what_turns_its_body() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/02_01.bvh");
        let capture = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
        let config = SimConfig {
            controller: ControllerKind::Torque,
            model: BodyModel::Constrained,
            residual: false,
            gravity: 0.0,
            ground: false,
            ..SimConfig::default()
        };
        let frame = |k: usize| JointFrame { positions: capture.positions(k), rotations: Some(capture.rotations(k)), velocities: None };
        let mut sim = Simulation::new(&capture, &config, frame(0)).unwrap();
        let links = sim.plan.links.clone();
        let leaves: Vec<usize> = (0..links.len()).filter(|&l| !links.iter().any(|o| o.parent == links[l].child) && !links[l].fixed).collect();
        assert!(leaves.len() >= 4, "{leaves:?}");
        // The leaf's angular momentum about the anchor, and `v_A × p`.
        let about_anchor = |sim: &Simulation, l: usize| {
            let c = links[l].child;
            let (s, m) = (sim.world.state(c), sim.world.mass(c));
            let a = sim.world.pose(c) * links[l].child_anchor;
            let p = s.velocity * m;
            let spin = sim.world.current_inertia_times(c, s.angular_velocity);
            let v_a = s.velocity + s.angular_velocity.cross(a - s.com);
            ((spin + (s.com - a).cross(p)).as_dvec3(), v_a.cross(p).as_dvec3())
        };
        let dt = sim.dt;
        let (mut with_motors, mut feed_forward_only, mut scale) = (0.0f64, 0.0f64, 0.0f64);
        for k in 1..40 {
            let before: Vec<_> = leaves.iter().map(|&l| about_anchor(&sim, l)).collect();
            sim.step(frame(k)).unwrap();
            for (&l, (l0, c0)) in leaves.iter().zip(&before) {
                let (l1, c1) = about_anchor(&sim, l);
                let measured = (l1 - *l0) / dt + (c0 + c1) / 2.0;
                let feed_forward = sim.last_link_torques[l];
                let reported = feed_forward + sim.world.link_motor_torque(l).as_dvec3();
                with_motors += (measured - reported).length_squared();
                feed_forward_only += (measured - feed_forward).length_squared();
                scale += measured.length_squared();
            }
        }
        let (with_motors, feed_forward_only) = ((with_motors / scale).sqrt(), (feed_forward_only / scale).sqrt());
        eprintln!("relative rms error: with motors {with_motors:.3}, feed-forward only {feed_forward_only:.3}");
        // Measured: 0.15 with the motors (the read-back is the frame's last substep), 1.44 without.
        assert!(with_motors < 0.3 && with_motors < 0.5 * feed_forward_only, "with motors {with_motors:.3}, feed-forward only {feed_forward_only:.3}");
    }
}
