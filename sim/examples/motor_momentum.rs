//! Diagnostics: does one motorised spherical joint of Rapier conserve angular momentum?
//! Two capsules in free space (no gravity), linked at a shared end; the joint's angular motors
//! drive them from a 40° bend towards straight while one spins. No external force or torque
//! acts, so the total linear and angular momentum should stay what they are after the first step. Prints the largest drift relative to
//! the sum of the bodies' own momenta, with and without motors.
//!
//! `cargo run --release -p mocapsim-sim --example motor_momentum`
use rapier3d::prelude::*;

fn drift(linked: bool, motors: bool, gyroscopic: bool) -> (f64, f64) {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut joints = ImpulseJointSet::new();
    let half = Vec3::new(0.0, 0.2, 0.0);
    let bend = glam::Quat::from_rotation_z(0.7);
    let a = bodies.insert(RigidBodyBuilder::dynamic().gyroscopic_forces_enabled(gyroscopic).can_sleep(false));
    let b = bodies.insert(
        RigidBodyBuilder::dynamic().pose(Pose::from_parts(half + bend * half, bend)).angvel(Vec3::new(1.0, 0.5, 3.0)).gyroscopic_forces_enabled(gyroscopic).can_sleep(false),
    );
    colliders.insert_with_parent(ColliderBuilder::capsule_y(0.2, 0.03).density(1000.0), a, &mut bodies);
    colliders.insert_with_parent(ColliderBuilder::capsule_y(0.2, 0.03).density(300.0), b, &mut bodies);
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
    params.dt = 1.0 / 120.0;
    let (mut pipeline, mut islands, mut broad, mut narrow) = (PhysicsPipeline::new(), IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
    let (mut multibody, mut soft, mut ccd) = (MultibodyJointSet::new(), SoftBodySet::new(), CCDSolver::new());
    let (mut worst_p, mut worst_l) = (0.0f64, 0.0f64);
    let mut start: Option<(glam::DVec3, glam::DVec3)> = None;
    for _ in 0..120 {
        pipeline.step(Vec3::ZERO, &params, &mut islands, &mut broad, &mut narrow, &mut bodies, &mut colliders, &mut joints, &mut multibody, &mut soft, &mut ccd, &(), &());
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

fn main() {
    for (linked, motors, gyroscopic) in [(true, true, true), (true, true, false), (true, false, true), (false, false, true)] {
        let (p, l) = drift(linked, motors, gyroscopic);
        println!("linked {linked:5}, motors {motors:5}, gyroscopic {gyroscopic:5}: linear drift {p:.2e}, angular drift {l:.2e}");
    }
}
