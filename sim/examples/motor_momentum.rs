//! Diagnostics: does one motorised spherical joint of Rapier conserve angular momentum?
//! Two bodies in free space (no gravity), linked at a shared point; the joint's angular motors
//! drive them from a 40° bend towards straight while one spins. No external force or torque
//! acts, so the total linear and angular momentum should stay what they are after the first
//! step. Prints the largest drift relative to the sum of the bodies' own momenta, with and
//! without motors, for capsules (anisotropic inertia, as our bones) and balls (isotropic).
//!
//! What it shows (Rapier 0.36.1, 2026-12-17): balls conserve angular momentum to about 1e-5
//! (1e-6 at a 1 ms step), capsules leak it: about 3× their own momenta over one second, with
//! motors or without, and the rate does not fall with a smaller step (`DT=0.001`) or more
//! solver iterations (`ITERS=16`). Free capsules (unlinked) drift only 2e-3 (gyroscopic
//! integration). So the leak is in the joint solve with anisotropic inertia, not in our
//! torques: the torque mode's momentum test is bounded by it (sim/tests/torque_controller.rs).
//!
//! The motors here are Rapier's default acceleration-based ones; the `torque` law's are now
//! force-based (`link_motor_inertia` in `sim/src/world.rs`), and its momentum test still shows
//! the same order of leak (0.24 of the bodies' momenta over 60 frames of 02_01).
//!
//! `cargo run -p mocapsim-sim --example motor_momentum` (optional `DT=seconds`, `ITERS=n`)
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
    let mut joint: GenericJoint = SphericalJointBuilder::new().local_anchor1(half).local_anchor2(-half).into();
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
    for _ in 0..(1.0 / params.dt).round() as usize {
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
