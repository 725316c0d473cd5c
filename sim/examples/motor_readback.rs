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
        let params = IntegrationParameters { dt: 1.0 / 120.0, num_solver_iterations: substeps, ..Default::default() };
        let mut world = PhysicsWorld { gravity: Vec3::ZERO, integration_parameters: params, ..PhysicsWorld::default() };
        let half = Vec3::new(0.0, 0.2, 0.0);
        let bend = glam::Quat::from_rotation_z(0.7);
        let a = world.insert_body(RigidBodyBuilder::fixed());
        let b = world.insert_body(RigidBodyBuilder::dynamic().pose(Pose::from_parts(bend * half, bend)).can_sleep(false));
        world.insert_collider(ColliderBuilder::capsule_y(0.2, 0.03).density(1000.0), Some(b));
        world.bodies[b].recompute_mass_properties_from_colliders(&world.colliders);
        let mut joint: GenericJoint = SphericalJointBuilder::new().local_anchor1(Vec3::ZERO).local_anchor2(-half).into();
        for axis in [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ] {
            joint.set_motor(axis, 0.0, 0.0, 20.0, 1.0);
            joint.set_motor_model(axis, MotorModel::ForceBased);
        }
        let link = world.insert_impulse_joint(a, b, joint);
        // The capsule's angular momentum about the fixed anchor (the origin).
        let momentum = |world: &PhysicsWorld| {
            let rb = &world.bodies[b];
            let local = &rb.mass_properties().local_mprops;
            let frame = *rb.rotation() * local.principal_inertia_local_frame;
            let spin = frame * (local.principal_inertia() * (frame.inverse() * rb.angvel()));
            rb.center_of_mass().cross(rb.linvel() * rb.mass()) + spin
        };
        print!("substeps {substeps}: ");
        for step in 0..6 {
            let before = momentum(&world);
            world.step();
            let measured = (momentum(&world) - before) / params.dt;
            let j = &world.impulse_joints.get(link).expect("the link").data;
            let frame = j.local_frame1.rotation;
            let impulse: Vec3 = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ]
                .into_iter()
                .zip(Vec3::AXES)
                .map(|(axis, e)| frame * e * j.motors[axis as usize].impulse)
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
