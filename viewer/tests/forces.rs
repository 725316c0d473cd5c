//! The force overlay: a `torque` run of a real walk gives the viewer one residual and one ground
//! value per simulated frame, with the ground carrying the weight (a `pd` run: its controller
//! carrying it, arrows hidden by default), and a force's arrow is as long
//! as the issue asks (the body weight M·g = half the figure's height). If these broke, the arrows
//! and the force plot would show numbers that are not the run's, or at a scale nobody can read.

use glam::Vec3;
use mocapsim_sim::{BodyModel, ControllerKind, SimConfig};
use mocapsim_viewer::forces::{WEIGHT_ARROW_HEIGHTS, arrow_segment};
use mocapsim_viewer::sim_backend::{CaptureSource, SimBackend};

const WALK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/02_01.bvh");

#[test]
fn a_torque_walk_has_a_residual_per_frame_and_the_ground_carries_the_weight() {
    let config = SimConfig { controller: ControllerKind::Torque, model: BodyModel::Constrained, ..SimConfig::default() };
    let backend = SimBackend::load(CaptureSource::new(WALK), &config).expect("load the fixture");
    let playback = backend.playback(&config).expect("simulate");
    assert_eq!(playback.validate(), Ok(()));
    let run = backend.simulated(&config).expect("the kept run");
    let forces = playback.forces.as_ref().expect("a torque run has forces");
    assert!(forces.shown_by_default, "torque runs show their arrows");
    assert_eq!(forces.frames.len(), playback.num_frames());
    // One value per simulated frame: every frame but the initial pose, as the run recorded.
    let residual: Vec<f64> = (0..playback.num_frames()).filter_map(|i| forces.residual_pct(i)).collect();
    let ground: Vec<f64> = (0..playback.num_frames()).filter_map(|i| forces.ground_pct(i)).collect();
    assert_eq!(residual.len(), playback.num_frames() - 1);
    assert_eq!(residual.len(), run.output.physics.len());
    assert_eq!(ground.len(), residual.len());
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    println!("{} frames: ground carried {:.1} %, residual {:.1} % of the weight on average", ground.len(), mean(&ground), mean(&residual));
    assert!(mean(&ground) > 80.0, "ground carried {} % on average", mean(&ground));
    // The viewer's shares are the simulator's own (its ground share is along the floor normal,
    // the viewer's along up; 02_01's floor is all but level).
    let metrics = &run.output.metrics;
    assert!((mean(&residual) - metrics.external_wrench.force_mean_pct_weight).abs() < 0.5, "residual {} %", mean(&residual));
    assert!((mean(&ground) - metrics.contact.mean_pct_weight).abs() < 1.0, "ground {} %", mean(&ground));
    // The ground arrow stands at the feet, under the root; both arrows are drawn.
    let frame = forces.frames[1].expect("a stepped frame");
    assert!(frame.feet.y < frame.root.y - 0.5, "feet {} root {}", frame.feet, frame.root);
    assert_eq!(forces.arrows(1).len(), 2);
    // The settings panel shows each body's mass as the run had it: de Leva's shares of 70 kg
    // here (a thigh far above the 1 kg of the paper's bodies), summing to the figure's mass.
    let thigh = playback.joint_names.iter().position(|n| n == "LeftLeg").expect("the thigh's joint");
    let thigh_mass = playback.joint_masses[thigh].expect("the thigh has a body");
    assert!((5.0..15.0).contains(&thigh_mass), "thigh {thigh_mass} kg");
    let total: f64 = playback.joint_masses.iter().flatten().sum();
    assert!((total - run.output.info.body_mass).abs() < 0.5, "{total} kg against {} kg", run.output.info.body_mass);
}

#[test]
fn a_pd_walk_hides_its_arrows_by_default_and_is_held_up_by_the_controller() {
    let config = SimConfig::default();
    let backend = SimBackend::load(CaptureSource::new(WALK), &config).expect("load the fixture");
    let playback = backend.playback(&config).expect("simulate");
    let forces = playback.forces.as_ref().expect("every run has forces");
    assert!(!forces.shown_by_default);
    let residual: Vec<f64> = (0..playback.num_frames()).filter_map(|i| forces.residual_pct(i)).collect();
    let mean = residual.iter().sum::<f64>() / residual.len() as f64;
    assert!(mean > 80.0, "pd's external force carries the weight: {mean} %");
}

#[test]
fn an_arrow_of_the_body_weight_is_half_the_figure_high() {
    let (weight, height) = (686.0, 1.7);
    let anchor = Vec3::new(0.3, 0.05, -0.2);
    let (tail, tip) = arrow_segment(Vec3::new(0.0, weight, 0.0), anchor, weight, height).expect("arrow");
    assert_eq!(WEIGHT_ARROW_HEIGHTS, 0.5);
    assert_eq!(tail, anchor);
    assert!((tip - tail - Vec3::new(0.0, 0.85, 0.0)).length() < 1e-5, "{tip}");
    // Linear in the force, along its direction; a tenth of the weight sideways is a tenth as long.
    let (_, tip) = arrow_segment(Vec3::new(-68.6, 0.0, 0.0), anchor, weight, height).expect("arrow");
    assert!((tip - anchor - Vec3::new(-0.085, 0.0, 0.0)).length() < 1e-5, "{tip}");
    // A taller figure gets longer arrows; no weight or height, no arrow.
    let (_, tip) = arrow_segment(Vec3::new(0.0, weight, 0.0), anchor, weight, 3.4).expect("arrow");
    assert!((tip.y - anchor.y - 1.7).abs() < 1e-5);
    assert_eq!(arrow_segment(Vec3::Y, anchor, 0.0, height), None);
    assert_eq!(arrow_segment(Vec3::Y, anchor, weight, f32::NAN), None);
}
