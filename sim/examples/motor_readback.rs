//! Diagnostics: what a force-based joint motor's written-back `impulse` means. A capsule hangs
//! from a fixed body by a spherical joint whose angular motors pull it from a 40° bend towards
//! straight, with no gravity: the only torque about the (fixed) anchor is the motors'. Compares
//! the change of the capsule's angular momentum about the anchor over each step with the motor
//! impulses Rapier writes back, for several substep counts.
//!
//! What it shows (Rapier 0.36.1, 2026-12-21): the written-back impulse is the last substep's
//! alone and acts on the parent, so the child's torque is `−impulse·substeps/dt` along each
//! motor axis. With one substep that is the step's torque exactly (10.152 against 10.153 N·m);
//! with 2–8 it is the last substep's, 4–15 % below the step's mean here, where the motor's
//! pull halves within a few steps. `SkeletonWorld::link_motor_torque` reads the motors so.
//!
//! `cargo run -p mocapsim-sim --example motor_readback`
use rapier3d::prelude::*;

fn main() {
    for substeps in [1usize, 2, 4, 8] {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut joints = ImpulseJointSet::new();
        let half = Vec3::new(0.0, 0.2, 0.0);
        let bend = glam::Quat::from_rotation_z(0.7);
        let a = bodies.insert(RigidBodyBuilder::fixed());
        let b = bodies.insert(RigidBodyBuilder::dynamic().pose(Pose::from_parts(bend * half, bend)).can_sleep(false));
        colliders.insert_with_parent(ColliderBuilder::capsule_y(0.2, 0.03).density(1000.0), b, &mut bodies);
        let mut joint: GenericJoint = SphericalJointBuilder::new().local_anchor1(Vec3::ZERO).local_anchor2(-half).into();
        for axis in [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ] {
            joint.set_motor(axis, 0.0, 0.0, 20.0, 1.0);
            joint.set_motor_model(axis, MotorModel::ForceBased);
        }
        let jh = joints.insert(a, b, joint, true);
        let params = IntegrationParameters { dt: 1.0 / 120.0, num_solver_iterations: substeps, ..Default::default() };
        let (mut pipeline, mut islands, mut broad, mut narrow) =
            (PhysicsPipeline::new(), IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
        let (mut multibody, mut soft, mut ccd) = (MultibodyJointSet::new(), SoftBodySet::new(), CCDSolver::new());
        let momentum = |bodies: &RigidBodySet| {
            let rb = &bodies[b];
            let local = &rb.mass_properties().local_mprops;
            let frame = *rb.rotation() * local.principal_inertia_local_frame;
            let spin = frame * (local.principal_inertia() * (frame.inverse() * rb.angvel()));
            rb.center_of_mass().cross(rb.linvel() * rb.mass()) + spin
        };
        print!("substeps {substeps}: ");
        for step in 0..6 {
            let before = momentum(&bodies);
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
            let measured = (momentum(&bodies) - before) / params.dt;
            let j = &joints.get(jh).unwrap().data;
            let frame = j.local_frame1.rotation;
            let impulse: Vec3 = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ]
                .into_iter()
                .enumerate()
                .map(|(i, axis)| {
                    let mut e = Vec3::ZERO;
                    e[i] = 1.0;
                    frame * e * j.motors[axis as usize].impulse
                })
                .sum();
            if step % 2 == 1 {
                print!(
                    "τ {:.4} vs impulse/dt {:.4} (×substeps {:.4}) | ",
                    measured.z,
                    impulse.z / params.dt,
                    impulse.z * substeps as f32 / params.dt
                );
            }
        }
        println!();
    }
}
