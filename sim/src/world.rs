//! The Rapier world for one run: bodies, ground and links built from a [`BodyPlan`] into
//! Rapier's own [`PhysicsWorld`], and the few operations the simulation loop needs (state,
//! forces, one step, joint gaps) by body and link index.

use crate::body_plan::{BodyPlan, BodyShape, BodySpec, TOE_RADIUS_FRACTION};
use crate::controller::BodyState;
use crate::setup::RunSetup;
use glam::{Quat, Vec3};
use rapier3d::na::Unit;
use rapier3d::prelude::*;

/// Body colliders touch the ground only; ground touches bodies only.
const BODY_GROUPS: InteractionGroups = InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
const GROUND_GROUPS: InteractionGroups = InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

/// Biased solver sweeps per substep: a second one halves joint drift at no measurable cost.
const PGS_ITERATIONS: usize = 2;

/// Sweeps on demanding frames (very fast turns, or a glitch of the capture that the links must
/// be held through).
const PGS_ITERATIONS_DEMANDING: usize = 4;

/// The `torque` law's link motors: their gains are the `pd` gains of a law this many times
/// as fast (stiffness `Kp·G²·I`, damping `Kf·G·I`, see [`link_motor_inertia`]); implicit
/// motors stay stable there.
pub const LINK_MOTOR_GAIN: f32 = 2.0;

/// The ground contact's spring frequency under the `torque` law (Hz).
pub const TORQUE_GROUND_FREQUENCY: f32 = 300.0;

/// The ground contact spring's damping ratio under the `torque` law (critical; Rapier's
/// default, 10, lets a loaded foot chatter on its 300 Hz spring).
pub const TORQUE_GROUND_DAMPING_RATIO: f32 = 1.0;

/// Stabilization (position-correcting) sweeps per substep under the `torque` law, whose links
/// and contacts carry the weight (Rapier's default is 1).
pub const TORQUE_STABILIZATION_ITERATIONS: usize = 2;

/// The three angular axes a link's motors drive.
const ANGULAR_AXES: [JointAxis; 3] = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ];

/// A body's initial pose and velocity.
#[derive(Debug, Clone, Copy)]
pub struct InitialBody {
    /// Centre of mass.
    pub com: Vec3,
    /// Orientation.
    pub rotation: Quat,
    /// Centre-of-mass velocity.
    pub velocity: Vec3,
    /// Angular velocity.
    pub angular_velocity: Vec3,
}

/// A skeleton in Rapier: the world holding its bodies, ground and links, and their handles in
/// the order of the [`BodyPlan`].
pub struct SkeletonWorld {
    physics: PhysicsWorld,
    /// Body `i` of the plan.
    handles: Vec<RigidBodyHandle>,
    /// Link `k` of the plan.
    links: Vec<ImpulseJointHandle>,
}

impl std::fmt::Debug for SkeletonWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // Rapier's world has no `Debug`; its size is what a reader needs.
        f.debug_struct("SkeletonWorld").field("bodies", &self.handles.len()).field("links", &self.links.len()).finish()
    }
}

/// The body's mass and inertia: its shape, the branches of a compound, and the point masses
/// at their ends.
fn mass_properties(spec: &BodySpec) -> MassProperties {
    let mut props = match spec.shape {
        BodyShape::Sphere { .. } => MassProperties::from_ball(1.0, spec.inertia_radius),
        BodyShape::Capsule { half, radius } => MassProperties::from_capsule(1.0, -half, half, radius),
    };
    props.set_mass(spec.shape_mass as f32, true);
    if spec.extra_mass > 0.0 {
        props += MassProperties::new(spec.joint_point(), spec.extra_mass as f32, Vec3::ZERO);
    }
    let radius = spec.shape.radius();
    for branch in &spec.branches {
        let mut bone = MassProperties::from_capsule(1.0, spec.base_point(), branch.end, radius);
        bone.set_mass(branch.mass as f32, true);
        props += bone;
        if branch.extra_mass > 0.0 {
            props += MassProperties::new(branch.end, branch.extra_mass as f32, Vec3::ZERO);
        }
    }
    props
}

/// The inertia `I` that scales a link's motor gains into torques: half the child body's largest
/// principal moment, the reduced inertia `1/(1/I + 1/I)` of two such bodies.
///
/// The same `I` on every axis makes the motor equally stiff about each one. Rapier's
/// acceleration-based motor instead scales each axis by the pair's inertia about it, which is
/// tiny about a limb's long axis: the leg chain then twists freely, a swinging foot lands turned
/// by 15° on average (02_01) and its ankle wrestles friction through stance, so the foot
/// skids. With this `I`: 6°, and 02_01's skating falls from 3.5 to 2.0 mm per frame
/// (docs/results.md, section 6).
pub fn link_motor_inertia(child: &BodySpec) -> f32 {
    0.5 * mass_properties(child).principal_inertia().max_element()
}

/// The body's colliders: its shape, a capsule per branch of a compound, and a foot's heel and
/// toe-tip balls.
fn colliders(spec: &BodySpec) -> Vec<ColliderBuilder> {
    let radius = spec.shape.radius();
    let own = match spec.shape {
        BodyShape::Sphere { .. } => ColliderBuilder::ball(radius),
        BodyShape::Capsule { half, .. } => ColliderBuilder::capsule_from_endpoints(-half, half, radius),
    };
    let branches = spec.branches.iter().map(|br| ColliderBuilder::capsule_from_endpoints(spec.base_point(), br.end, radius));
    let foot = matches!(spec.shape, BodyShape::Capsule { .. });
    let heel = spec.heel.filter(|_| foot).map(|at| ColliderBuilder::ball(radius).translation(at));
    let toe = spec.toe.filter(|_| foot).map(|at| ColliderBuilder::ball(radius * TOE_RADIUS_FRACTION).translation(at));
    std::iter::once(own).chain(branches).chain(heel).chain(toe).collect()
}

impl SkeletonWorld {
    /// Builds the world. `initial[i]` is body `i`'s starting state; `turns_bodies` says whether
    /// the controller commands torques (its bodies then have gyroscopic forces cancelled).
    pub fn new(plan: &BodyPlan, setup: &RunSetup, initial: &[InitialBody], dt: f32, turns_bodies: bool) -> SkeletonWorld {
        // The `torque` law's feedback on each link's relative orientation runs in Rapier's
        // implicit joint motors (stable at the gains a stiff joint needs).
        let motors = setup.torque.is_some().then(|| {
            let (kp, kf) = (setup.params.kp as f32, setup.params.kf as f32);
            (kp * LINK_MOTOR_GAIN * LINK_MOTOR_GAIN, kf * LINK_MOTOR_GAIN)
        });
        let up = setup.space.up_vector();
        let mut params = IntegrationParameters {
            dt,
            num_solver_iterations: setup.substeps.for_rotation(0.0),
            num_internal_pgs_iterations: PGS_ITERATIONS,
            // Rapier's tolerances are in metres; scale them with the figure (BVH units are ~17× larger).
            length_unit: (setup.figure_height / 1.7) as f32,
            // The ground is a half-space, which nothing can tunnel through; CCD would only cost time.
            max_ccd_substeps: 0,
            ..IntegrationParameters::default()
        };
        if setup.torque.is_some() {
            // Under `torque` the ground carries the figure's weight: Rapier's default static
            // contact spring (60 Hz) lets the feet sink 7 mm into it (02_01); 300 Hz keeps them
            // within a millimetre.
            params.static_contact_softness.natural_frequency = TORQUE_GROUND_FREQUENCY;
            params.contact_softness.natural_frequency = TORQUE_GROUND_FREQUENCY;
            // A critically damped ground spring and a second stabilization sweep per substep:
            // measured on 02_01, penetration 1.08 → 0.67 mm, residual 5.2 → 4.7 % of the weight,
            // foot skating 4.7 → 3.5 mm per frame (docs/results.md, section 6).
            params.static_contact_softness.damping_ratio = TORQUE_GROUND_DAMPING_RATIO;
            params.contact_softness.damping_ratio = TORQUE_GROUND_DAMPING_RATIO;
            params.num_internal_stabilization_iterations = TORQUE_STABILIZATION_ITERATIONS;
        }
        let mut physics = PhysicsWorld { gravity: -up * setup.gravity as f32, integration_parameters: params, ..PhysicsWorld::default() };
        let mut handles = Vec::with_capacity(plan.bodies.len());
        for (spec, init) in plan.bodies.iter().zip(initial) {
            let origin = init.com - init.rotation * spec.local_com();
            let body = RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(origin, init.rotation))
                .linvel(init.velocity)
                .angvel(init.angular_velocity)
                .can_sleep(false)
                .linear_damping(0.0)
                .angular_damping(0.0)
                .gyroscopic_forces_enabled(!(turns_bodies && spec.controlled))
                .additional_mass_properties(mass_properties(spec));
            // The body first, then colliders only where it can touch the ground (of density 0:
            // its mass is the plan's), rather than Rapier's one-collider `insert`.
            let h = physics.insert_body(body);
            if let Some(ground) = setup.ground.filter(|_| spec.ground_contact) {
                for c in colliders(spec) {
                    physics.insert_collider(c.density(0.0).friction(ground.friction).collision_groups(BODY_GROUPS), Some(h));
                }
            }
            physics.bodies[h].recompute_mass_properties_from_colliders(&physics.colliders);
            handles.push(h);
        }
        if let Some(ground) = setup.ground {
            let normal = ground.normal.normalize();
            let plane = ColliderBuilder::halfspace(Unit::new_unchecked(normal))
                .translation(normal * ground.height)
                .friction(ground.friction)
                .collision_groups(GROUND_GROUPS);
            physics.insert_collider(plane, None);
        }
        let mut links = Vec::with_capacity(plan.links.len());
        for link in &plan.links {
            let (p, c) = (handles[link.parent], handles[link.child]);
            let joint: GenericJoint = if link.fixed {
                let relative = initial[link.parent].rotation.inverse() * initial[link.child].rotation;
                FixedJointBuilder::new()
                    .local_frame1(Pose::from_parts(link.parent_anchor, relative))
                    .local_frame2(Pose::from_translation(link.child_anchor))
                    .contacts_enabled(false)
                    .into()
            } else {
                let mut joint: GenericJoint =
                    SphericalJointBuilder::new().local_anchor1(link.parent_anchor).local_anchor2(link.child_anchor).contacts_enabled(false).into();
                if let Some((stiffness, damping)) = motors.filter(|_| plan.bodies[link.child].controlled) {
                    let relative = initial[link.parent].rotation.inverse() * initial[link.child].rotation;
                    joint.set_local_frame1(Pose::from_parts(link.parent_anchor, relative));
                    let inertia = link_motor_inertia(&plan.bodies[link.child]);
                    for axis in ANGULAR_AXES {
                        joint.set_motor(axis, 0.0, 0.0, stiffness * inertia, damping * inertia);
                        joint.set_motor_model(axis, MotorModel::ForceBased);
                    }
                }
                joint
            };
            links.push(physics.insert_impulse_joint(p, c, joint));
        }
        SkeletonWorld { physics, handles, links }
    }

    /// Puts every body of `plan` in the state `bodies[i]` (as [`SkeletonWorld::new`] starts
    /// them), e.g. back on the target after a cut in the capture. Link motors keep their targets.
    pub fn place(&mut self, plan: &BodyPlan, bodies: &[InitialBody]) {
        for ((spec, body), &h) in plan.bodies.iter().zip(bodies).zip(&self.handles) {
            let b = &mut self.physics.bodies[h];
            b.set_position(Pose::from_parts(body.com - body.rotation * spec.local_com(), body.rotation), true);
            b.set_linvel(body.velocity, true);
            b.set_angvel(body.angular_velocity, true);
        }
    }

    /// Number of bodies.
    pub fn body_count(&self) -> usize {
        self.handles.len()
    }

    /// Body `i`'s state.
    pub fn state(&self, i: usize) -> BodyState {
        let b = &self.physics.bodies[self.handles[i]];
        BodyState { com: b.center_of_mass(), velocity: b.linvel(), rotation: *b.rotation(), angular_velocity: b.angvel() }
    }

    /// Body `i`'s frame: origin and orientation.
    pub fn pose(&self, i: usize) -> Pose {
        *self.physics.bodies[self.handles[i]].position()
    }

    /// Body `i`'s mass.
    pub fn mass(&self, i: usize) -> f32 {
        self.physics.bodies[self.handles[i]].mass()
    }

    /// Body `i`'s world inertia applied to `v`.
    pub fn inertia_times(&self, i: usize, v: Vec3) -> Vec3 {
        self.physics.bodies[self.handles[i]].mass_properties().effective_angular_inertia() * v
    }

    /// Body `i`'s world inertia at its current orientation applied to `v` (Rapier refreshes
    /// its world inertia only at the start of a step; this one is never a step behind).
    pub fn current_inertia_times(&self, i: usize, v: Vec3) -> Vec3 {
        let b = &self.physics.bodies[self.handles[i]];
        let local = &b.mass_properties().local_mprops;
        let frame = *b.rotation() * local.principal_inertia_local_frame;
        frame * (local.principal_inertia() * (frame.inverse() * v))
    }

    /// Sets the force and torque body `i` receives during the next step (and only then).
    pub fn set_control(&mut self, i: usize, force: Vec3, torque: Vec3) {
        let b = &mut self.physics.bodies[self.handles[i]];
        b.reset_forces(false);
        b.reset_torques(false);
        b.add_force(force, false);
        b.add_torque(torque, false);
    }

    /// Advances one frame in `substeps` substeps, with extra solver sweeps when `demanding`.
    pub fn step(&mut self, substeps: usize, demanding: bool) {
        let params = &mut self.physics.integration_parameters;
        params.num_solver_iterations = substeps;
        params.num_internal_pgs_iterations = if demanding { PGS_ITERATIONS_DEMANDING } else { PGS_ITERATIONS };
        self.physics.step();
    }

    /// Distance between the two anchor points of link `k` (simulation units).
    pub fn link_gap(&self, k: usize) -> f32 {
        let Some(j) = self.physics.impulse_joints.get(self.links[k]) else { return 0.0 };
        let a = self.physics.bodies[j.body1()].position() * j.data.local_anchor1();
        let b = self.physics.bodies[j.body2()].position() * j.data.local_anchor2();
        a.distance(b)
    }

    /// Number of links.
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// The orientation of link `k`'s parent body, when the link has motors.
    fn motorised_parent_rotation(&self, k: usize) -> Option<Quat> {
        let j = self.physics.impulse_joints.get(self.links[k])?;
        (!j.data.motor_axes.is_empty()).then(|| *self.physics.bodies[j.body1()].rotation())
    }

    /// The world orientation of link `k`'s motor axes (its parent-side joint frame), when the
    /// link has motors.
    fn motor_basis(&self, k: usize) -> Option<Quat> {
        let parent_rotation = self.motorised_parent_rotation(k)?;
        Some(parent_rotation * self.physics.impulse_joints.get(self.links[k])?.data.local_frame1.rotation)
    }

    /// The length of one solver substep (s). One substep is the step over
    /// `num_solver_iterations` while no body asks for extra solver iterations and joints are not
    /// warm-started (both hold in `SkeletonWorld`).
    fn substep_dt(&self) -> f32 {
        let params = &self.physics.integration_parameters;
        params.dt / params.num_solver_iterations.max(1) as f32
    }

    /// Aims link `k`'s motors (if it has them) at the child's orientation `relative` in the
    /// parent's frame, turning at `angular_velocity` (world) relative to the parent.
    pub fn set_link_target(&mut self, k: usize, relative: Quat, angular_velocity: Vec3) {
        let Some(parent_rotation) = self.motorised_parent_rotation(k) else { return };
        let Some(j) = self.physics.impulse_joints.get_mut(self.links[k], false) else { return };
        let anchor = j.data.local_frame1.translation;
        j.data.set_local_frame1(Pose::from_parts(anchor, relative));
        let basis = parent_rotation * relative;
        for (axis, e) in ANGULAR_AXES.into_iter().zip(Vec3::AXES) {
            let m = j.data.motors[axis as usize];
            j.data.set_motor(axis, 0.0, (basis * e).dot(angular_velocity), m.stiffness, m.damping);
        }
    }

    /// The torque link `k`'s motors applied to its child body over the last step (world axes;
    /// the parent got the opposite); zero for a link without motors. Rapier writes back each
    /// motor's impulse of the step's last substep only, so this is that substep's torque, not
    /// the frame's mean: 4–15 % off where the pull changes fast (`cargo run -p mocapsim-sim
    /// --example motor_readback`), 15 % rms on a walk's leaf links (the test in
    /// `sim/src/simulation.rs`).
    pub fn link_motor_torque(&self, k: usize) -> Vec3 {
        let (Some(basis), Some(j)) = (self.motor_basis(k), self.physics.impulse_joints.get(self.links[k])) else { return Vec3::ZERO };
        let impulse: Vec3 = ANGULAR_AXES.into_iter().zip(Vec3::AXES).map(|(axis, e)| basis * e * j.data.motors[axis as usize].impulse).sum();
        // The impulse is the parent's side of the pair: the child gets the opposite.
        -impulse / self.substep_dt()
    }

    /// Caps link `k`'s motors so that their torque is at most `budget` (N·m in simulation
    /// units) in any direction: each axis gets a share `budget·w_i/|w|`, `w_i` the part of
    /// `towards` (world axes, e.g. the motors' last torque) along the axis, at least a tenth of
    /// `|towards|` (equal shares when it is zero). The shares' squares sum to `budget²`, so the
    /// motors can use the whole budget along `towards`.
    pub fn set_link_motor_cap(&mut self, k: usize, budget: f32, towards: Vec3) {
        let Some(basis) = self.motor_basis(k) else { return };
        let floor = 0.1 * towards.length();
        let w = Vec3::from_array(std::array::from_fn(|i| (basis * Vec3::AXES[i]).dot(towards).abs().max(floor)));
        let shares = if w.length() > 0.0 { w / w.length() } else { Vec3::splat(1.0 / 3f32.sqrt()) };
        let Some(j) = self.physics.impulse_joints.get_mut(self.links[k], false) else { return };
        for (i, axis) in ANGULAR_AXES.into_iter().enumerate() {
            j.data.set_motor_max_force(axis, budget * shares[i]);
        }
    }

    /// True when one of link `k`'s motor axes was held at its cap (its share of the limit, see
    /// [`SkeletonWorld::set_link_motor_cap`]) in the last step's last substep.
    pub fn link_motor_saturated(&self, k: usize) -> bool {
        let Some(j) = self.physics.impulse_joints.get(self.links[k]) else { return false };
        let substep = self.substep_dt();
        ANGULAR_AXES.iter().any(|&axis| {
            let m = j.data.motors[axis as usize];
            m.max_force < f32::MAX && m.impulse.abs() >= 0.999 * m.max_force * substep
        })
    }

    /// The world position of link `k`'s anchor on its child body (simulation units).
    pub fn link_point(&self, k: usize) -> Vec3 {
        let Some(j) = self.physics.impulse_joints.get(self.links[k]) else { return Vec3::ZERO };
        self.physics.bodies[j.body2()].position() * j.data.local_anchor2()
    }

    /// The force and torque body `i` was set to receive (see [`SkeletonWorld::set_control`]).
    pub fn control(&self, i: usize) -> (Vec3, Vec3) {
        let b = &self.physics.bodies[self.handles[i]];
        (b.user_force(), b.user_torque())
    }
}
