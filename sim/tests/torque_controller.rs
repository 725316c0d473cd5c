//! The `torque` controller's physical invariants: it moves the figure by joint torques alone
//! (equal and opposite on the two bodies of each link) plus, when allowed, a residual on the
//! root; with no gravity, ground or residual the figure's momentum is conserved while its
//! joints move; a figure holding a standing pose stays up on torques alone; the ground carries
//! the weight of a walk while the residual stays small. If any of these broke, the mode would
//! be a puppet again (or a figure that cannot stand), whatever its tracking error.

use glam::DVec3;
use mocapsim_bvh::{Bvh, Capture, CaptureOptions, Motion, TPosePolicy, write_bvh};
use mocapsim_sim::{BodyModel, BodyShape, ControllerKind, JointFrame, PreparedCapture, Record, SimConfig, Simulation, run};
use std::f64::consts::{PI, TAU};

fn fixture(name: &str) -> PreparedCapture {
    let path = format!("{}/../fixtures/bvh/{name}.bvh", env!("CARGO_MANIFEST_DIR"));
    PreparedCapture::new(&Capture::load(&path, CaptureOptions::default()).unwrap())
}

fn torque(residual: bool) -> SimConfig {
    SimConfig { controller: ControllerKind::Torque, model: BodyModel::Constrained, residual, ..SimConfig::default() }
}

fn simulate_frames(capture: &PreparedCapture, config: &SimConfig, frames: usize, mut each: impl FnMut(&Simulation)) {
    let frame = |k: usize| JointFrame { positions: capture.positions(k), rotations: Some(capture.rotations(k)), velocities: None };
    let mut sim = Simulation::new(capture, config, frame(0)).unwrap();
    for k in 1..frames {
        sim.step(frame(k)).unwrap();
        each(&sim);
    }
}

#[test]
fn only_the_root_gets_an_external_force_and_torques_come_in_pairs() {
    let capture = fixture("02_01");
    for residual in [true, false] {
        let config = torque(residual);
        let mut checked = 0;
        // 35 frames with the residual off keep the test short (the figure walks the whole of
        // 02_01 now; it fell after about 40 frames when this test was written).
        simulate_frames(&capture, &config, if residual { 120 } else { 35 }, |sim| {
            let plan = sim.plan();
            let root = plan.root_body().unwrap();
            let controls = sim.applied_controls();
            let mut pairs = vec![DVec3::ZERO; controls.len()];
            for (link, t) in plan.links.iter().zip(sim.link_torques()) {
                pairs[link.child] += *t;
                pairs[link.parent] -= *t;
            }
            let scale = pairs.iter().map(|t| t.length()).fold(1e-3, f64::max);
            for (i, (force, torque)) in controls.iter().enumerate() {
                if i == root {
                    if !residual {
                        assert_eq!(force.length(), 0.0, "root force with the residual off");
                        assert!((torque.as_dvec3() - pairs[i]).length() < 1e-5 * scale);
                    }
                    continue;
                }
                // Read back from Rapier: no external force, and the torque is the links' pairs.
                assert_eq!(force.length(), 0.0, "body {i} (joint {}) got a force", plan.bodies[i].joint);
                assert!((torque.as_dvec3() - pairs[i]).length() < 1e-5 * scale, "body {i}: {torque} vs {}", pairs[i]);
            }
            if !residual {
                let net: DVec3 = controls.iter().map(|c| c.1.as_dvec3()).sum();
                assert!(net.length() < 1e-5 * scale, "net external torque {net}");
            }
            checked += 1;
        });
        assert_eq!(checked, if residual { 119 } else { 34 });
    }
}

/// Linear momentum is conserved to about 1e-6 of the bodies' summed momenta; angular momentum
/// is not (0.24 of them over 60 frames of 02_01). Rapier 0.36 builds each step's velocity
/// updates (every joint's lever arms and every body's world inertia) once and reuses them in
/// all of the step's substeps, while the bodies turn: the drift is the same at 1 to 16
/// substeps and 2 to 32 solver sweeps, but falls as 0.24, 0.14, 0.032, 0.0086 when each frame
/// is split into 1, 2, 4, 8 Rapier steps (measured 2026-12-22, docs/results.md section 6).
/// This bound pins today's drift so that a change adding more shows.
const ANGULAR_DRIFT: f64 = 0.3;

#[test]
fn without_gravity_ground_or_residual_momentum_is_conserved_while_the_joints_move() {
    let capture = fixture("02_01");
    let config = SimConfig { gravity: 0.0, ground: false, ..torque(false) };
    let frame = |k: usize| JointFrame { positions: capture.positions(k), rotations: Some(capture.rotations(k)), velocities: None };
    let mut sim = Simulation::new(&capture, &config, frame(0)).unwrap();
    let (p0, l0) = sim.total_momentum();
    // The momentum scale: the sum of every body's momentum magnitude (what "relative" is to).
    let scale = |sim: &Simulation| sim.momenta().iter().map(|(p, l)| f64::from(p.length() + l.length())).sum::<f64>();
    let s0 = scale(&sim);
    let mut turned = 0.0f64;
    let start: Vec<_> = sim.body_poses().iter().map(|b| b.rotation).collect();
    let (mut worst_p, mut worst_l) = (0.0f64, 0.0f64);
    // 60 frames: a floating figure that cannot follow its walking targets is more than five
    // figure heights from them ("diverged") after about 100.
    for k in 1..60 {
        if let Err(e) = sim.step(frame(k)) {
            panic!("{e} (frame {k}); drift so far: linear {worst_p:.2e}, angular {worst_l:.2e}");
        }
        let (p, l) = sim.total_momentum();
        let s = s0.max(scale(&sim));
        worst_p = worst_p.max((p - p0).length() / s);
        worst_l = worst_l.max((l - l0).length() / s);
    }
    eprintln!("relative drift: linear {worst_p:.2e}, angular {worst_l:.2e}");
    assert!(worst_p < 1e-5, "linear momentum drifted by {worst_p:.2e} of the bodies' momenta");
    assert!(worst_l < ANGULAR_DRIFT, "angular momentum drifted by {worst_l:.2e} of the bodies' momenta");
    for (b, q0) in sim.body_poses().iter().zip(&start) {
        turned = turned.max(b.rotation.angle_between(*q0));
    }
    assert!(turned > 0.3, "the joints should have moved (largest turn {turned} rad)");
}

/// A capture that holds frame 1 of `name` for `frames` frames.
fn standing(name: &str, frames: usize) -> PreparedCapture {
    let path = format!("{}/../fixtures/bvh/{name}.bvh", env!("CARGO_MANIFEST_DIR"));
    let capture = Capture::load(&path, CaptureOptions { tpose: TPosePolicy::Keep, ..CaptureOptions::default() }).unwrap();
    let bvh = &capture.bvh;
    let row = bvh.motion.frame(1).to_vec();
    let values: Vec<f64> = (0..frames).flat_map(|_| row.iter().copied()).collect();
    let held = Bvh { skeleton: bvh.skeleton.clone(), motion: Motion::new(bvh.motion.frame_time(), bvh.skeleton.channel_count(), values).unwrap() };
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("standing.bvh");
    let mut bytes = Vec::new();
    write_bvh(&held, &mut bytes).unwrap();
    std::fs::write(&file, bytes).unwrap();
    PreparedCapture::new(&Capture::load(&file, CaptureOptions { tpose: TPosePolicy::Keep, ..CaptureOptions::default() }).unwrap())
}

#[test]
fn a_figure_holding_a_standing_pose_for_two_seconds_stays_up_on_torques_alone() {
    let capture = standing("12_01", 241);
    let out = run(&capture, &torque(false), Record::default()).unwrap();
    let m = &out.metrics;
    assert_eq!(m.fell_at_frame, None, "it fell");
    assert_eq!(m.frames, 240);
    assert_eq!(m.external_wrench.force_max_pct_weight, 0.0, "residual off means no external force");
    // The ground carries the weight (within the few per cent of settling onto it).
    assert!((m.contact.mean_pct_weight - 100.0).abs() < 5.0, "ground carried {} %", m.contact.mean_pct_weight);
    // 25 mm: the error goal of the torque mode for walking; standing still must meet it.
    assert!(m.mpjpe_mm < 25.0, "mean error {} mm", m.mpjpe_mm);
}

#[test]
fn a_walk_is_carried_by_the_ground_with_a_small_residual() {
    let capture = fixture("02_01");
    let out = run(&capture, &torque(true), Record::default()).unwrap();
    let m = &out.metrics;
    assert_eq!(m.fell_at_frame, None);
    // The goals with margin: ≤ 25 mm mean error, ≤ 5 % of the weight as residual
    // (measured 7.6 mm and 0.8 %; the bounds leave room for solver changes, not for a puppet,
    // which needs 100 %).
    assert!(m.mpjpe_mm < 25.0, "mean error {} mm", m.mpjpe_mm);
    assert!(m.external_wrench.force_mean_pct_weight < 10.0, "residual {} % of weight", m.external_wrench.force_mean_pct_weight);
    // No lunge at either end: the smoothed targets keep the capture's pace up to its first and
    // last frames (measured peak 13 % of the weight; 119 % when the smoothing window shrank
    // there, which started the figure nearly still and 4 cm behind).
    assert!(m.external_wrench.force_max_pct_weight < 30.0, "peak residual {} % of weight", m.external_wrench.force_max_pct_weight);
    assert!(m.contact.mean_pct_weight > 90.0, "ground carried {} %", m.contact.mean_pct_weight);
    // The same walk under pd: the controller carries the weight, the ground nothing.
    let pd = run(&capture, &SimConfig::default(), Record::default()).unwrap().metrics;
    assert!(pd.external_wrench.force_mean_pct_weight > 90.0, "pd residual {} %", pd.external_wrench.force_mean_pct_weight);
    // Joint torques are reported for torque runs only.
    assert!(m.joints.iter().any(|j| j.torque_rms_nm.is_some_and(|t| t > 1.0)));
    assert!(pd.joints.iter().all(|j| j.torque_rms_nm.is_none()));
    // The masses are de Leva's over 70 kg.
    assert!((out.info.body_mass - 70.0).abs() < 1.0, "{} kg", out.info.body_mass);
}

/// A run's stance fails the contact plan's test: the target smoothing blurs its short stances
/// into the swing, and its floor is not one height. Where no point passes, the plan falls back
/// to the feet's ends near the ground, so the legs carry the run
/// instead of the residual (141_02: measured 5.1 % of the weight, 51 % without the fallback),
/// and with the residual off the figure runs the whole capture (86 of 111 frames without it).
#[test]
fn a_run_is_carried_by_the_ground_where_its_stance_hides_from_the_capture() {
    let capture = fixture("141_02");
    let m = run(&capture, &torque(true), Record::default()).unwrap().metrics;
    assert!(m.external_wrench.force_mean_pct_weight < 10.0, "residual {} % of weight", m.external_wrench.force_mean_pct_weight);
    assert!(m.contact.mean_pct_weight > 90.0, "ground carried {} %", m.contact.mean_pct_weight);
    assert!(m.mpjpe_mm < 25.0, "mean error {} mm", m.mpjpe_mm);
    let off = run(&capture, &torque(false), Record::default()).unwrap().metrics;
    // Residual-off falls are chaotic (docs/results.md, section 6): the bound leaves room for
    // that, not for the 86 frames of the figure without the fallback.
    assert!(off.frames > 100, "fell at {:?}", off.fell_at_frame);
}

/// CMU's foot bone ends at the ball of the foot (`ToeBase`); the toes are its End Site. The
/// feet get a toe tip there, so the figure rolls over its toes at toe-off instead of dragging
/// the ball of the foot along the floor, and its feet skate at most half as much as the
/// capture's (02_01: measured 0.4 against 1.03 mm per frame; 0.78 without the toe tips).
#[test]
fn the_feet_push_off_from_their_toes_and_skate_at_most_half_as_much_as_the_capture() {
    let capture = fixture("02_01");
    let out = run(&capture, &torque(true), Record::default()).unwrap();
    let sim = Simulation::new(
        &capture,
        &torque(true),
        JointFrame { positions: capture.positions(0), rotations: Some(capture.rotations(0)), velocities: None },
    )
    .unwrap();
    let plan = sim.plan();
    let toed: Vec<&str> = plan.bodies.iter().filter(|b| b.toe.is_some()).map(|b| capture.names[b.joint].as_str()).collect();
    assert_eq!(toed, ["LeftToeBase", "RightToeBase"], "the bodies ending at the balls of the feet");
    for b in plan.bodies.iter().filter(|b| b.toe.is_some()) {
        // Ahead of the ball of the foot (the capsule's end at its joint) by about the toes'
        // length, half the foot's bone in CMU's rig.
        let (BodyShape::Capsule { half, .. }, Some(toe)) = (b.shape, b.toe) else { panic!("a foot is a capsule") };
        let (ahead, foot) = ((toe - half).dot(half.normalize()), 2.0 * half.length());
        let name = &capture.names[b.joint];
        assert!(ahead > 0.2 * foot, "{name}: the tip {ahead} ahead of the ball along a foot of {foot}");
        assert!((toe - half).length() < 0.8 * foot, "{name}: the tip {} from the ball", (toe - half).length());
    }
    let p = out.metrics.plausibility.as_ref().expect("a ground");
    assert!(p.sim.skate_mm <= 0.5 * p.capture.skate_mm, "skating {} mm per frame against the capture's {}", p.sim.skate_mm, p.capture.skate_mm);
    assert!(p.sim.penetration_mm <= 1.0, "penetration {} mm", p.sim.penetration_mm);

    // A zero-length End Site (re-exports write them) is a marker, not toes: no toe tip.
    let path = format!("{}/../fixtures/bvh/02_01.bvh", env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(path).unwrap();
    for toe in ["JOINT LeftToeBase", "JOINT RightToeBase"] {
        let at = text.find(toe).unwrap();
        let site = at + text[at..].find("End Site").unwrap();
        let offset = site + text[site..].find("OFFSET").unwrap();
        let line_end = offset + text[offset..].find('\n').unwrap();
        text.replace_range(offset..line_end, "OFFSET 0 0 0");
    }
    let markers = PreparedCapture::new(&Capture::from_bvh(Bvh::parse(text.as_bytes(), "markers.bvh").unwrap(), CaptureOptions::default()));
    assert_eq!(markers.end_site[markers.names.iter().position(|n| n == "LeftToeBase").unwrap()], Some(DVec3::ZERO));
    let sim = Simulation::new(
        &markers,
        &torque(true),
        JointFrame { positions: markers.positions(0), rotations: Some(markers.rotations(0)), velocities: None },
    )
    .unwrap();
    assert!(sim.plan().bodies.iter().all(|b| b.toe.is_none()), "no toes on zero-length End Sites");
}

#[test]
fn the_floor_is_fitted_through_the_stance_feet_and_the_capture_stands_on_it() {
    let capture = fixture("02_01");
    let out = run(&capture, &torque(true), Record::default()).unwrap();
    // 02_01's lowest toe rises by ~5.7 cm over the walk: a tilt of about a degree.
    let tilt = out.info.floor_tilt_deg.unwrap();
    assert!((0.3..2.0).contains(&tilt), "tilt {tilt}°");
    assert_eq!(out.info.floor_fit, Some(mocapsim_sim::FloorSource::Stance));
    let p = out.metrics.plausibility.as_ref().unwrap();
    assert!(p.capture.penetration_mm < 2.0 && p.capture.float_mm < 10.0, "{p:?}");
    // The ground holds the feet: about a millimetre deep (measured 0.0 mm with the toe tips,
    // 0.4 before; 7 mm with Rapier's default contact spring). They skate less than the
    // capture's (measured 0.4 vs 1.0 mm per frame; the test of the toe tips holds half); this
    // bound catches a foot that slides freely (tens of mm per frame).
    assert!(p.sim.penetration_mm < 1.5, "{p:?}");
    assert!(p.sim.skate_mm < 8.0 * p.capture.skate_mm.max(0.5), "{p:?}");
}

/// A stance foot points where the capture's does. The link motors are equally stiff about
/// every axis (`link_motor_inertia` in `sim/src/world.rs`). With Rapier's acceleration-based
/// motors a leg twisted freely about its long axes, so a swinging foot landed turned and its
/// ankle wrestled friction through stance: the foot skidded (02_01's skating 3.5 mm per frame,
/// 1.5 after, 0.4 with the toe tips of 2026-12-22). Measured on this test's frames (2026-12-21): 5.7°; 11.4° with the old motors and today's
/// contact split (16.8° with neither change), 34° with force-based gains left on Rapier's
/// acceleration-based model.
#[test]
fn stance_feet_point_where_the_captures_do() {
    let capture = fixture("02_01");
    let feet: Vec<(usize, usize)> = ["Left", "Right"]
        .iter()
        .map(|side| (capture.find(&format!("{side}Foot")).unwrap(), capture.find(&format!("{side}ToeBase")).unwrap()))
        .collect();
    // Heading about the capture's up axis (+Y).
    let heading = |v: DVec3| v.x.atan2(v.z);
    let out = run(&capture, &torque(true), Record { poses: true, ..Record::default() }).unwrap();
    let (mut sum, mut count) = (0.0f64, 0usize);
    // `positions[i]` is motion frame `i` (the first is the initial pose).
    for (k, simulated) in out.positions.iter().enumerate().skip(1) {
        let (before, truth) = (capture.positions(k - 1), capture.positions(k));
        for &(ankle, toe) in &feet {
            let bone = truth[toe] - truth[ankle];
            let step = truth[toe] - before[toe];
            // Stance: the capture's toe still (under 2 mm a frame, 0.035 CMU units) and its foot
            // flat (the bone less than 30° from level).
            if step.length() < 0.035 && bone.y.abs() < 0.5 * bone.length() {
                let turn = heading(simulated[toe] - simulated[ankle]) - heading(bone);
                sum += ((turn + PI).rem_euclid(TAU) - PI).abs().to_degrees();
                count += 1;
            }
        }
    }
    assert!(count > 100, "{count} stance frames");
    let mean = sum / count as f64;
    eprintln!("stance foot heading error: {mean:.1}° over {count} foot frames");
    assert!(mean < 8.0, "stance feet turned {mean:.1}° from the capture's on average");
}

#[test]
fn torque_limits_cut_and_report() {
    let capture = fixture("02_01");
    let mut config = torque(true);
    config.frames = Some([1, 60]);
    config.max_torque.insert("LeftUpLeg".into(), 5.0);
    let out = run(&capture, &config, Record::default()).unwrap();
    let knee_link = out.metrics.joints.iter().find(|j| j.name == "LeftUpLeg").unwrap();
    assert!(knee_link.torque_limited_frames > 0, "{knee_link:?}");
    assert!(knee_link.torque_peak_nm.unwrap() <= 5.0 + 1e-6, "{knee_link:?}");
    let other = out.metrics.joints.iter().find(|j| j.name == "RightUpLeg").unwrap();
    assert_eq!(other.torque_limited_frames, 0);
}

/// A limit holds a link's motors as well as its feed-forward torque: a forearm allowed
/// 0.05 N·m cannot be held up and hangs, and the reported torque (feed-forward and motor
/// feedback together) stays within the limit. Before the motors were capped, they held the
/// hand within 8 mm of the capture whatever the limit.
#[test]
fn a_torque_limit_holds_the_motors_too() {
    let capture = fixture("02_01");
    let mut config = torque(true);
    config.frames = Some([1, 120]);
    let free = run(&capture, &config, Record::default()).unwrap().metrics;
    config.max_torque.insert("LeftForeArm".into(), 0.05);
    let limited = run(&capture, &config, Record::default()).unwrap().metrics;
    let joint = |m: &mocapsim_sim::Metrics, name: &str| m.joints.iter().find(|j| j.name == name).unwrap().clone();
    let elbow = joint(&limited, "LeftForeArm");
    assert!(elbow.torque_peak_nm.unwrap() <= 0.05 + 1e-6, "{elbow:?}");
    assert!(elbow.torque_limited_frames > 100, "{elbow:?}");
    // Measured: the hand 60 mm from the capture on average, 0.8 mm without the limit.
    let (hand, hand_free) = (joint(&limited, "LeftHand").mpjpe_mm, joint(&free, "LeftHand").mpjpe_mm);
    assert!(hand > 30.0 && hand_free < 3.0, "hand {hand} mm limited, {hand_free} mm free");
}

/// Each joint's own mass is the one `[masses]` sets for it (what the viewer's mass column
/// shows and edits): a point mass on a bodiless joint is that joint's, not added to the body
/// it rides on.
#[test]
fn each_joint_reports_its_own_mass() {
    let capture = fixture("02_01");
    let mut config = torque(true);
    config.frames = Some([1, 3]);
    let plain = run(&capture, &config, Record::default()).unwrap();
    config.masses.insert("LHipJoint".into(), 20.0);
    let heavy = run(&capture, &config, Record::default()).unwrap();
    let index = |name: &str| capture.names.iter().position(|n| n == name).unwrap();
    let (hips, lhip) = (index("Hips"), index("LHipJoint"));
    assert_eq!(plain.joint_masses[lhip], None, "a zero-length joint adds no mass unless set");
    assert_eq!(heavy.joint_masses[lhip], Some(20.0));
    assert_eq!(heavy.joint_masses[hips], plain.joint_masses[hips], "the pelvis keeps its own share");
    // The body carrying both weighs their sum.
    let root_body = |out: &mocapsim_sim::RunOutput| out.bodies.iter().find(|(j, _)| *j == hips).unwrap().1;
    assert!((root_body(&heavy) - root_body(&plain) - 20.0).abs() < 1e-9);
    // Every joint's own mass sums to the figure's.
    let total: f64 = plain.joint_masses.iter().flatten().sum();
    assert!((total - plain.info.body_mass).abs() < 1e-6, "{total} against {}", plain.info.body_mass);
}

#[test]
fn a_fall_stops_only_a_torque_run() {
    let capture = fixture("141_02");
    // The paper's law with a tiny gain lags far behind the capture: reported, not stopped.
    let lagging = SimConfig { controller: ControllerKind::Paper, kf: Some(2.0), ..SimConfig::default() };
    let m = run(&capture, &lagging, Record::default()).unwrap().metrics;
    assert!(m.fell_at_frame.is_some(), "the root should be more than 0.5 m off");
    assert_eq!(m.frames, 111, "a paper run goes on to the end");
    // A torque run with neither residual nor ground falls and stops there.
    let m = run(&capture, &SimConfig { ground: false, ..torque(false) }, Record::default()).unwrap().metrics;
    let fell = m.fell_at_frame.expect("141_02 falls without a residual or a ground");
    assert_eq!(m.frames, fell - 1, "measured frames 2..=fell");
}
