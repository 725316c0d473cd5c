//! Rigs whose root is a ground-level mover (iClone's `RL_BoneRoot`, Unreal's `root`): a
//! handle on the floor carrying the pelvis by a bone of hip height. Taken as a body, it put a
//! sphere on the floor and a 1 m "bone" with the trunk's mass under the figure, fitted the floor
//! through the handle (under the feet), and gave the residual to the handle: iClone's jog needed
//! 110 % of the weight as residual while the ground carried 1 %. These tests wrap CMU's 02_01
//! in such a mover, so the figure is the same walk, and check that it is simulated as the walk.

mod common;
use common::farthest_from_the_run;
use mocapsim_bvh::{Bvh, Capture, CaptureOptions};
use mocapsim_sim::export::{STRETCH_TOLERANCE_M, simulated_bvh};
use mocapsim_sim::{BodyModel, ConfigError, ControllerKind, KvScale, PreparedCapture, Record, RunSetup, SimConfig, run};

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/02_01.bvh");

/// The mover's height under the hips, CMU units: above the walk's highest hips (17.8), so the
/// mover is under the floor at every frame.
const HIP_HEIGHT: f64 = 18.0;

/// 02_01 with a root `mover` put above its `Hips`: the fixture's header from `ROOT Hips` up to
/// `hips_header` becomes `replacement` (which opens the mover and the hips), and each motion
/// row the values `row` gives.
fn wrap_fixture(hips_header: &str, replacement: &str, row: impl Fn(&[f64]) -> Vec<f64>) -> String {
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    let (hierarchy, motion) = text.split_once("MOTION").unwrap();
    assert!(hierarchy.contains(hips_header), "the fixture's header changed");
    let hierarchy = hierarchy.replacen(hips_header, replacement, 1).trim_end().to_string() + "\n}\n";
    let mut lines = motion.trim_start().lines();
    let mut out = format!("{hierarchy}MOTION\n{}\n{}\n", lines.next().unwrap(), lines.next().unwrap());
    for line in lines {
        let v: Vec<f64> = line.split_whitespace().map(|x| x.parse().unwrap()).collect();
        out += &(row(&v).iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" ") + "\n");
    }
    out
}

/// The mover's channels, then the hips' rotations and every other joint's values of `v`.
fn with_mover(mover: [f64; 6], hips: &[f64], v: &[f64]) -> Vec<f64> {
    mover.iter().chain(hips).chain(&v[6..]).copied().collect()
}

/// 02_01 with a mover root under its hips: the mover takes the hips' translation lowered by
/// [`HIP_HEIGHT`], and the hips hang from it at that offset with their own rotation, so every
/// joint of the walk is where it was.
fn wrapped_text() -> String {
    wrap_fixture(
        "ROOT Hips\n{\n\tOFFSET 0.00000 0.00000 0.00000\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation ",
        &format!(
            "ROOT mover\n{{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Hips\n\t{{\n\tOFFSET 0 {HIP_HEIGHT} 0\n\tCHANNELS 3 Zrotation Yrotation Xrotation"
        ),
        |v| with_mover([v[0], v[1] - HIP_HEIGHT, v[2], 0.0, 0.0, 0.0], &v[3..6], v),
    )
}

fn wrapped_capture() -> Capture {
    let bvh = Bvh::parse(wrapped_text().as_bytes(), "02_01_mover.bvh").unwrap();
    Capture::from_bvh(bvh, CaptureOptions::default())
}

fn wrapped() -> PreparedCapture {
    PreparedCapture::new(&wrapped_capture())
}

fn plain() -> PreparedCapture {
    PreparedCapture::new(&Capture::load(FIXTURE, CaptureOptions::default()).unwrap())
}

fn torque() -> SimConfig {
    SimConfig { controller: ControllerKind::Torque, model: BodyModel::Constrained, ..SimConfig::default() }
}

#[test]
fn the_wrapped_walk_is_the_walk() {
    let (w, p) = (wrapped(), plain());
    assert_eq!(w.joint_count(), p.joint_count() + 1);
    let worst = (0..p.frame_count())
        .flat_map(|k| (0..p.joint_count()).map(move |j| (k, j)))
        .map(|(k, j)| w.positions(k)[j + 1].distance(p.positions(k)[j]))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "joints moved by {worst} units");
}

#[test]
fn a_mover_root_is_found_and_a_pelvis_root_is_not() {
    let setup = RunSetup::new(&torque(), &wrapped()).unwrap();
    assert_eq!(setup.mover_carrier, Some(1), "the hips carry the mover");
    assert_eq!(RunSetup::new(&torque(), &plain()).unwrap().mover_carrier, None);
    // A property of the rig: a run over a few frames builds the same bodies.
    let part = SimConfig { frames: Some([100, 120]), ..torque() };
    assert_eq!(RunSetup::new(&part, &wrapped()).unwrap().mover_carrier, Some(1));
}

/// A frame or two where the mover is not the lowest joint (a glitch) leave it a mover; a mover
/// above the figure in many frames is a body part.
#[test]
fn a_few_frames_above_the_feet_do_not_make_a_mover_a_body_part() {
    let lifted = |every: usize| {
        let text = wrapped_text();
        let (head, motion) = text.split_once("Frame Time: .0083333\n").unwrap();
        let rows: Vec<String> = motion
            .lines()
            .enumerate()
            .map(|(k, line)| {
                let mut v: Vec<String> = line.split_whitespace().map(str::to_string).collect();
                if k % every == every - 1 {
                    // The mover turned upside down: the figure hangs below it.
                    v[5] = "180".to_string();
                }
                v.join(" ")
            })
            .collect();
        let text = format!("{head}Frame Time: .0083333\n{}\n", rows.join("\n"));
        PreparedCapture::new(&Capture::from_bvh(Bvh::parse(text.as_bytes(), "lifted.bvh").unwrap(), CaptureOptions::default()))
    };
    assert_eq!(RunSetup::new(&torque(), &lifted(200)).unwrap().mover_carrier, Some(1), "one frame in 200");
    assert_eq!(RunSetup::new(&torque(), &lifted(10)).unwrap().mover_carrier, None, "one frame in 10");
}

/// A root under a single joint that carries no joints of its own (pybvh's two-joint fixture,
/// hips and head) is the figure's bottom, not a handle under it.
#[test]
fn a_root_under_a_lone_joint_is_not_a_mover() {
    let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n JOINT Head\n {\n  OFFSET 0 12 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n  End Site\n  {\n   OFFSET 0 3 0\n  }\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.04\n0 90 0 1 2 3 4 5 6\n1 91 1 2 3 4 5 6 7\n2 92 2 3 4 5 6 7 8\n";
    let capture = PreparedCapture::new(&Capture::from_bvh(Bvh::parse(text.as_bytes(), "toy.bvh").unwrap(), CaptureOptions::default()));
    assert_eq!(RunSetup::new(&torque(), &capture).unwrap().mover_carrier, None);
}

#[test]
fn a_mover_root_has_no_body_and_the_floor_is_under_the_feet() {
    let (w, p) = (wrapped(), plain());
    let (ws, ps) = (RunSetup::new(&torque(), &w).unwrap(), RunSetup::new(&torque(), &p).unwrap());
    let plan = mocapsim_sim::BodyPlan::new(&w, &ws).unwrap();
    assert_eq!(plan.body_of_joint[0], None);
    assert_eq!(plan.root_joint, 1);
    assert_eq!(plan.root_body(), plan.body_of_joint[1]);
    assert_eq!(plan.bodies.len(), mocapsim_sim::BodyPlan::new(&p, &ps).unwrap().bodies.len(), "the same bodies as the plain walk");
    // The floor is fitted through the feet, as for the plain walk, not through the mover.
    let (wf, pf) = (ws.ground.unwrap().floor, ps.ground.unwrap().floor);
    assert!((wf.offset - pf.offset).abs() < 1e-6 && wf.normal.distance(pf.normal) < 1e-9, "{wf:?} vs {pf:?}");
}

#[test]
fn the_wrapped_walk_is_carried_by_the_ground_as_the_walk_is() {
    let config = torque();
    let capture = wrapped_capture();
    let prepared = PreparedCapture::new(&capture);
    let w = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
    let p = run(&plain(), &config, Record::default()).unwrap().metrics;
    let m = &w.metrics;
    assert_eq!(m.fell_at_frame, None);
    // The plain walk: 2.7 % residual, the ground carrying 100 %. With the mover as a body the
    // residual held a 1 m bone with the trunk's mass up off the floor.
    let (wr, pr) = (m.external_wrench.force_mean_pct_weight, p.external_wrench.force_mean_pct_weight);
    assert!((wr - pr).abs() < 1.0, "residual {wr} % against the plain walk's {pr} %");
    assert!((m.contact.mean_pct_weight - p.contact.mean_pct_weight).abs() < 2.0, "ground {} %", m.contact.mean_pct_weight);
    // Each figure joint tracks as in the plain walk; the mover is measured at the hips' point
    // plus the capture's offset, so its error is the hips'.
    for (k, joint) in p.joints.iter().enumerate() {
        let other = &m.joints[k + 1];
        assert!((other.mpjpe_mm - joint.mpjpe_mm).abs() < 1.0, "{}: {} mm against {} mm", joint.name, other.mpjpe_mm, joint.mpjpe_mm);
    }
    assert!((m.joints[0].mean_sq_err - m.joints[1].mean_sq_err).abs() < 1e-9 * m.joints[1].mean_sq_err.max(1.0));
    // The means are over the figure's joints, as the plain walk's (the mover is not counted
    // again beside the hips).
    assert!((m.mpjpe_mm - p.mpjpe_mm).abs() < 0.5, "{} mm against {} mm", m.mpjpe_mm, p.mpjpe_mm);
    let figure_mean = m.joints[1..].iter().map(|j| j.mpjpe_mm).sum::<f64>() / p.joints.len() as f64;
    assert!((m.mpjpe_mm - figure_mean).abs() < 1e-9, "the mover is left out of the mean");
    let (ws, ps) = (m.plausibility.as_ref().unwrap(), p.plausibility.as_ref().unwrap());
    assert!((ws.capture.float_mm - ps.capture.float_mm).abs() < 1e-6, "the mover is not the figure's lowest point");
    // The export writes the mover where the run has it, over the hips it carries.
    let exported = Bvh::parse(simulated_bvh(&capture, &prepared, &w).unwrap().to_bvh_string().as_bytes(), "exported").unwrap();
    let mm = farthest_from_the_run(&exported, &w) * w.info.metres_per_unit * 1000.0;
    assert!(mm <= STRETCH_TOLERANCE_M * 1000.0 + 1e-6, "the export is {mm} mm from the run");
}

/// 02_01 under a mover that stays where the walk starts, below the floor (bvhio's
/// `joint_Root` at the origin): the hips carry the walk's translation in position channels,
/// so the mover's offset from them changes every frame.
fn stationary_text() -> String {
    let (x0, y0, z0) = (10.0, -1.0, -30.0);
    wrap_fixture(
        "ROOT Hips\n{\n",
        "ROOT mover\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Hips\n\t{\n",
        |v| with_mover([x0, y0, z0, 0.0, 0.0, 0.0], &[v[0] - x0, v[1] - y0, v[2] - z0, v[3], v[4], v[5]], v),
    )
}

#[test]
fn a_mover_that_stays_behind_is_measured_where_the_capture_has_it() {
    let capture = PreparedCapture::new(&Capture::from_bvh(Bvh::parse(stationary_text().as_bytes(), "still.bvh").unwrap(), CaptureOptions::default()));
    let setup = RunSetup::new(&torque(), &capture).unwrap();
    assert_eq!(setup.mover_carrier, Some(1));
    let out = run(&capture, &torque(), Record { poses: true, ..Record::default() }).unwrap();
    let m = &out.metrics;
    assert_eq!(out.info.root_joint, "Hips");
    assert_eq!(out.info.mover_root.as_deref(), Some("mover"));
    // The walk leaves the mover 2 m behind; its point follows the capture's offset frame by
    // frame, so its error stays the hips' (a frozen offset would grow by the walk's length).
    assert!(
        (m.joints[0].mean_sq_err - m.joints[1].mean_sq_err).abs() < 1e-6 * m.joints[1].mean_sq_err.max(1.0),
        "{} vs {}",
        m.joints[0].mean_sq_err,
        m.joints[1].mean_sq_err
    );
    assert!(m.external_wrench.force_mean_pct_weight < 10.0, "residual {} %", m.external_wrench.force_mean_pct_weight);
    for (k, &frame) in out.frames.iter().enumerate() {
        let i = frame - capture.first_frame;
        let want = out.positions[k][1] + (capture.positions(i)[0] - capture.positions(i)[1]);
        assert!(out.positions[k][0].distance(want) < 1e-6, "frame {frame}: the mover at {} not {want}", out.positions[k][0]);
    }
}

/// Under `pd` a scale on the figure's root (the hips the mover carries) turns and translates
/// the figure faster, as the same scale on the plain walk's root does (it once went to the
/// mover, which left the hips' own turning unscaled).
#[test]
fn a_scale_on_the_carrier_is_a_scale_on_the_figures_root() {
    let config = SimConfig { scale: vec![KvScale { joint: "Hips".into(), kv: 1.5, frames: Some([50, 150]) }], ..SimConfig::default() };
    let w = run(&wrapped(), &config, Record::default()).unwrap().metrics;
    let p = run(&plain(), &config, Record::default()).unwrap().metrics;
    let unscaled = run(&plain(), &SimConfig::default(), Record::default()).unwrap().metrics;
    // The scaled figure leaves the capture by centimetres; both rigs leave it alike (within
    // 0.1 % measured; with the scale on the mover the left leg was 353.5 against 361.1 mm).
    assert!(p.mpjpe_mm > 10.0 * unscaled.mpjpe_mm, "the scale moves the figure: {} mm against {} mm", p.mpjpe_mm, unscaled.mpjpe_mm);
    for (k, joint) in p.joints.iter().enumerate() {
        let other = &w.joints[k + 1];
        assert!(
            (other.mpjpe_mm - joint.mpjpe_mm).abs() < 0.005 * joint.mpjpe_mm + 0.05,
            "{}: {} mm against {} mm",
            joint.name,
            other.mpjpe_mm,
            joint.mpjpe_mm
        );
    }
}

#[test]
fn naming_the_mover_where_a_body_is_needed_names_its_carrier() {
    let config = SimConfig { uncontrolled: vec!["mover".into()], ..torque() };
    let setup = RunSetup::new(&config, &wrapped()).unwrap();
    let err = mocapsim_sim::BodyPlan::new(&wrapped(), &setup).unwrap_err();
    match err {
        ConfigError::Invalid { key, message } => {
            assert_eq!(key, "uncontrolled");
            assert!(message.contains("`mover`") && message.contains("name `Hips` instead"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}
