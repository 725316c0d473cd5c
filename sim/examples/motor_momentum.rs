//! Diagnostics: does one motorised spherical joint of Rapier conserve angular momentum?
//! Two bodies in free space (no gravity), linked at a shared point; the joint's angular motors
//! drive them from a 40° bend towards straight while one spins. No external force or torque
//! acts, so the total linear and angular momentum should stay what they are after the first
//! step. Prints the largest drift relative to the sum of the bodies' own momenta, with and
//! without motors, for capsules (anisotropic inertia, as our bones) and balls (isotropic).
//!
//! What it shows (Rapier 0.36.1, re-measured 2026-12-22; `TORQUE`, `CONTACTS`, `DT` below):
//! - **Linked, without applied torques, the joint conserves angular momentum.** Capsules linked
//!   without motors drift 9e-5 of their momenta over one second, with motors 8e-3; the motors'
//!   drift falls with the step (2e-3 at `DT=0.002`, 4e-4 at `DT=0.0005`), so it is the
//!   integrator's, not a leak. Balls: 1e-5 and 8e-4. With gyroscopic forces off, capsules
//!   drift 0.23 (Rapier then keeps ω, not I·ω).
//! - **An earlier reading of this example was wrong.** It left the two capsules' own contact
//!   on (Rapier's joints collide their bodies by default; our links do not, see
//!   `contacts_enabled(false)` in `sim/src/world.rs`): their overlapping caps pushed on each
//!   other, and that showed as "capsules leak 3× their momenta per second". `CONTACTS=1` shows
//!   it again (3.1).
//! - **Pure torque pairs drift.** `TORQUE=0.1` puts an equal and opposite pure torque on the
//!   two bodies every step: the pair adds no angular momentum, yet capsules drift 0.08 linked
//!   and 0.29 free over a second (balls 2e-4 and 1e-5). Rapier adds `I⁻¹·τ·h` to ω with the
//!   world inertia of the step's start in every substep, and builds each joint's lever arms
//!   once per step, while the bodies turn. On the `torque` law's figure the drift falls only
//!   when each frame is split into several Rapier steps (docs/results.md, section 6; the test
//!   in `sim/tests/torque_controller.rs`).
//!
//! `cargo run -p mocapsim-sim --example motor_momentum` (optional `DT=seconds`, `ITERS=n`,
//! `TORQUE=N·m` for the torque pair, `CONTACTS=1` to let the two bodies collide)
use rapier3d::prelude::*;

fn drift(capsules: bool, linked: bool, motors: bool, gyroscopic: bool) -> (f64, f64) {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut joints = ImpulseJointSet::new();
    let half = Vec3::new(0.0, 0.2, 0.0);
    let bend = glam::Quat::from_rotation_z(0.7);
    let a = bodies.insert(RigidBodyBuilder::dynamic().gyroscopic_forces_enabled(gyroscopic).can_sleep(false));
    let b = bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(half + bend * half, bend))
            .angvel(Vec3::new(1.0, 0.5, 3.0))
            .gyroscopic_forces_enabled(gyroscopic)
            .can_sleep(false),
    );
    let shape = || if capsules { ColliderBuilder::capsule_y(0.2, 0.03) } else { ColliderBuilder::ball(0.1) };
    colliders.insert_with_parent(shape().density(1000.0), a, &mut bodies);
    colliders.insert_with_parent(shape().density(300.0), b, &mut bodies);
    let mut joint: GenericJoint =
        SphericalJointBuilder::new().local_anchor1(half).local_anchor2(-half).contacts_enabled(std::env::var_os("CONTACTS").is_some()).into();
    if motors {
        for axis in [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ] {
            joint.set_motor(axis, 0.0, 0.0, 2000.0, 90.0);
        }
    }
    if linked {
        joints.insert(a, b, joint, true);
    }
    let mut params = IntegrationParameters::default();
    params.dt = env_or("DT", 1.0 / 120.0);
    params.num_solver_iterations = env_or("ITERS", params.num_solver_iterations);
    let (mut pipeline, mut islands, mut broad, mut narrow) = (PhysicsPipeline::new(), IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
    let (mut multibody, mut soft, mut ccd) = (MultibodyJointSet::new(), SoftBodySet::new(), CCDSolver::new());
    let (mut worst_p, mut worst_l) = (0.0f64, 0.0f64);
    let mut start: Option<(glam::DVec3, glam::DVec3)> = None;
    // One second of motion, whatever the step.
    let pair: f32 = env_or("TORQUE", 0.0);
    for _ in 0..(1.0 / params.dt).round() as usize {
        if pair != 0.0 {
            let t = Vec3::new(0.3, 1.0, 0.2) * pair;
            bodies[a].reset_torques(false);
            bodies[a].add_torque(t, false);
            bodies[b].reset_torques(false);
            bodies[b].add_torque(-t, false);
        }
        pipeline.step(
            Vec3::ZERO,
            &params,
            &mut islands,
            &mut broad,
            &mut narrow,
            &mut bodies,
            &mut colliders,
            &mut joints,
            &mut multibody,
            &mut soft,
            &mut ccd,
            &(),
            &(),
        );
        let (mut p, mut l, mut scale) = (glam::DVec3::ZERO, glam::DVec3::ZERO, 0.0);
        for h in [a, b] {
            let rb = &bodies[h];
            let m = f64::from(rb.mass());
            let linear = rb.linvel().as_dvec3() * m;
            let local = &rb.mass_properties().local_mprops;
            let frame = *rb.rotation() * local.principal_inertia_local_frame;
            let spin = (frame * (local.principal_inertia() * (frame.inverse() * rb.angvel()))).as_dvec3();
            let own = rb.center_of_mass().as_dvec3().cross(linear) + spin;
            p += linear;
            l += own;
            scale += linear.length() + own.length();
        }
        // Measured from the state after the first step (the joint's first solve settles the
        // initial velocities onto the constraint).
        let (p0, l0) = *start.get_or_insert((p, l));
        if std::env::var_os("VERBOSE").is_some() {
            println!("  L = {l:.4} (start {l0:.4}), scale {scale:.4}");
        }
        worst_p = worst_p.max((p - p0).length() / scale);
        worst_l = worst_l.max((l - l0).length() / scale);
    }
    (worst_p, worst_l)
}

/// The environment variable `name` parsed, or `default` when it is not set.
fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn main() {
    for capsules in [true, false] {
        let shape = if capsules { "capsules" } else { "balls" };
        for (linked, motors, gyroscopic) in [(true, true, true), (true, true, false), (true, false, true), (false, false, true)] {
            let (p, l) = drift(capsules, linked, motors, gyroscopic);
            println!("{shape:8}: linked {linked:5}, motors {motors:5}, gyroscopic {gyroscopic:5}: linear drift {p:.2e}, angular drift {l:.2e}");
        }
    }
}
