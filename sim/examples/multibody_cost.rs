//! Measurement: one Rapier step of a 31-capsule tree linked by impulse joints (what the
//! constrained model uses) against the same tree linked by Rapier's multibody (reduced
//! coordinate) joints, at 1, 2 and 4 solver iterations.
//!
//! What it shows (Rapier 0.36.1, 2026-12-22, 2-core AMD EPYC VM; the figures are in
//! docs/measurements/multibody_2026-12-22.txt): a multibody step costs 70–114× an impulse-joint
//! step (1.3 ms against 19 µs at one iteration). Rapier factorizes the whole tree's dense
//! augmented mass matrix (96 degrees of freedom here), so reduced coordinates, which would
//! close the links exactly, are no way to a faster run (issue 13).
//!
//! `cargo run --release -p mocapsim-sim --example multibody_cost`
use rapier3d::prelude::*;
use std::time::Instant;

fn tree() -> Vec<(Option<usize>, Vec3)> {
    // (parent, offset of the child's base from the parent's base): a CMU-like 31-body tree.
    let mut t: Vec<(Option<usize>, Vec3)> = vec![(None, Vec3::ZERO)];
    let chain = |from: usize, dir: Vec3, n: usize, t: &mut Vec<(Option<usize>, Vec3)>| {
        let mut p = from;
        for _ in 0..n {
            t.push((Some(p), dir));
            p = t.len() - 1;
        }
        p
    };
    chain(0, Vec3::new(0.1, -0.2, 0.0), 5, &mut t);
    chain(0, Vec3::new(-0.1, -0.2, 0.0), 5, &mut t);
    let chest = chain(0, Vec3::new(0.0, 0.12, 0.0), 4, &mut t);
    chain(chest, Vec3::new(0.0, 0.1, 0.0), 2, &mut t);
    chain(chest, Vec3::new(0.15, 0.0, 0.0), 7, &mut t);
    chain(chest, Vec3::new(-0.15, 0.0, 0.0), 7, &mut t);
    t
}

fn run(multibody: bool, iters: usize, steps: usize) -> (f64, Vec3) {
    let mut world =
        PhysicsWorld { integration_parameters: IntegrationParameters { dt: 1.0 / 120.0, ..Default::default() }, ..PhysicsWorld::default() };
    world.integration_parameters.num_solver_iterations = iters;
    let t = tree();
    let mut base = Vec::new();
    let mut handles = Vec::new();
    for (parent, off) in &t {
        let b = parent.map_or(Vec3::new(0.0, 1.0, 0.0), |p: usize| base[p] + *off);
        base.push(b);
        let h = world.insert_body(RigidBodyBuilder::dynamic().translation(b).can_sleep(false).additional_mass_properties(MassProperties::new(
            Vec3::ZERO,
            1.0,
            Vec3::new(0.01, 0.002, 0.01),
        )));
        handles.push(h);
    }
    for (i, (parent, off)) in t.iter().enumerate() {
        if let Some(p) = parent {
            let joint = SphericalJointBuilder::new().local_anchor1(*off).local_anchor2(Vec3::ZERO).contacts_enabled(false);
            if multibody {
                world.insert_multibody_joint(handles[*p], handles[i], joint).expect("tree");
            } else {
                world.insert_impulse_joint(handles[*p], handles[i], joint);
            }
        }
    }
    let start = Instant::now();
    for s in 0..steps {
        for (k, h) in handles.iter().enumerate() {
            let phase = (s as f32) * 0.05 + k as f32;
            let body = &mut world.bodies[*h];
            body.reset_forces(false);
            // Gravity held up, plus a wobble: every body gets a force each step, as under `pd`.
            body.add_force(Vec3::new(phase.sin(), phase.cos(), (2.0 * phase).sin()) * 3.0 + Vec3::new(0.0, 9.81, 0.0), false);
        }
        world.step();
    }
    (start.elapsed().as_secs_f64() / steps as f64 * 1e6, world.bodies[handles[30]].translation())
}

fn main() {
    for iters in [1, 2, 4] {
        for round in 0..3 {
            let (imp, pi) = run(false, iters, 2000);
            let (mb, pm) = run(true, iters, 2000);
            println!(
                "iters {iters} round {round}: impulse joints {imp:.1} us/step (hand at {:.2?}), multibody {mb:.1} us/step (hand at {:.2?}), ratio {:.0}",
                pi.to_array(),
                pm.to_array(),
                mb / imp
            );
        }
    }
}
