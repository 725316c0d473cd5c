//! Exported BVH reproduces the simulated motion: parse it back, run forward kinematics, and
//! the joint positions match the simulated ones for every body model; the hierarchy, rotation
//! channel order and frame time are the original's, and frame numbers line up. And no reader
//! can misread it: Blender takes position channels in place of the OFFSET, three.js adds them,
//! and an export reads the same both ways, also from rigs whose own files do not (a Blender-style
//! rig with delta root channels, a MotionBuilder rig with an absolute root over a non-zero OFFSET).

mod common;
use common::{farthest_from_the_run, shared};

use glam::DVec3;
use mocapsim_bvh::{Bvh, Capture, CaptureOptions, Kinematics, PositionChannels, TPosePolicy};
use mocapsim_sim::export::{ExportJoints, STRETCH_TOLERANCE_M, simulated_bvh, simulated_bvh_with};
use mocapsim_sim::{BodyModel, ControllerKind, PreparedCapture, Record, SimConfig, run};
use std::path::PathBuf;

/// The rigid export keeps the original rig exactly (hierarchy, OFFSETs, channel order, frame
/// time) and is as close to the run as the run's own joint defects let a rigid rig be.
#[test]
fn a_rigid_export_keeps_the_rig_and_reproduces_the_simulated_positions() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
    let capture = Capture::load(path, CaptureOptions::default()).unwrap();
    let prepared = PreparedCapture::new(&capture);
    for model in [BodyModel::Independent, BodyModel::Skeleton, BodyModel::Constrained] {
        // Under-controlling only makes sense with links: an uncontrolled sphere or capsule on its
        // own simply falls, and no skeleton reaches it.
        let uncontrolled = if model == BodyModel::Constrained { vec!["LeftHand".into()] } else { Vec::new() };
        let config = SimConfig { model, uncontrolled, ..SimConfig::default() };
        let out = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
        let exported = simulated_bvh_with(&capture, &prepared, &out, ExportJoints::Rigid).unwrap();
        let again = Bvh::parse(exported.to_bvh_string().as_bytes(), "exported").unwrap();
        assert_eq!(again.skeleton, capture.bvh.skeleton);
        assert_eq!(again.motion.frame_time(), capture.bvh.motion.frame_time());
        assert_eq!(again.motion.frame_count(), capture.bvh.motion.frame_count(), "T-pose kept as frame 0");
        let worst = farthest_from_the_run(&again, &out);
        // A rigid skeleton reproduces a simulation exactly only as far as the simulation itself
        // is one: the skeleton model's unlinked capsules start a little off their parent's end.
        let mut defect: f64 = 0.0;
        for (k, poses) in out.poses.iter().enumerate() {
            for b in poses.iter().filter(|b| b.base.is_some()) {
                let start = b.origin - b.rotation * b.half;
                defect = defect.max(start.distance(out.positions[k][b.base.unwrap()]));
            }
        }
        let to_mm = out.info.metres_per_unit * 1000.0;
        let (mm, defect_mm) = (worst * to_mm, defect * to_mm);
        // Measured: independent 0.34 mm (no defect; their bones stretch a little, one rigid
        // skeleton cannot), constrained 0.33 mm (defect 0.28), skeleton 3.0 mm (defect 3.9).
        assert!(mm < 0.5 + 2.0 * defect_mm, "{model:?}: exported FK is {mm} mm from the simulation (its own joint defects reach {defect_mm} mm)");
        if model != BodyModel::Skeleton {
            assert!(mm < 1.0, "{model:?}: {mm} mm");
        }
    }
}

/// The default (exact) export puts every joint within the tolerance of the run under every
/// model and controller, the torque figure's opened links and the skeleton model's parted
/// capsules included, by giving the joints the run moved off the rig translation channels; the
/// hierarchy, names and rotation channel orders stay the original's.
#[test]
fn an_exact_export_reproduces_every_model_within_the_tolerance() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
    let capture = Capture::load(path, CaptureOptions::default()).unwrap();
    let prepared = PreparedCapture::new(&capture);
    let runs = [
        (BodyModel::Independent, ControllerKind::Pd),
        (BodyModel::Skeleton, ControllerKind::Pd),
        (BodyModel::Constrained, ControllerKind::Pd),
        (BodyModel::Constrained, ControllerKind::Paper),
        (BodyModel::Constrained, ControllerKind::Torque),
    ];
    let rotations = |j: &mocapsim_bvh::Joint| j.channels.iter().copied().filter(|c| c.is_rotation()).collect::<Vec<_>>();
    let mut moved_by_torque = 0;
    for (model, controller) in runs {
        // The torque figure at 4 substeps a frame (240 Hz, a quarter of its default rate): its
        // links, which carry the weight, then open past the tolerance, the case this test is
        // for. At the default rate they stay within it on these frames.
        let substeps = (controller == ControllerKind::Torque).then_some(4);
        let config = SimConfig { model, controller, frames: Some([1, 60]), substeps, ..SimConfig::default() };
        let out = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
        let exported = simulated_bvh(&capture, &prepared, &out).unwrap();
        let again = Bvh::parse(exported.to_bvh_string().as_bytes(), "exported").unwrap();
        let original = capture.bvh.skeleton.joints();
        assert_eq!(again.skeleton.len(), original.len());
        for (a, o) in again.skeleton.joints().iter().zip(original) {
            assert_eq!((&a.name, a.parent, rotations(a)), (&o.name, o.parent, rotations(o)), "{model:?} {controller:?}");
        }
        let mm = farthest_from_the_run(&again, &out) * out.info.metres_per_unit * 1000.0;
        assert!(mm <= STRETCH_TOLERANCE_M * 1000.0 + 1e-6, "{model:?} {controller:?}: {mm} mm");
        // A T-pose frame 0 is the capture's own (frames 1..=60 simulated, 0 dropped as T-pose).
        let (tpose, original) = (Kinematics::new(&again, PositionChannels::Replace).pose(0), capture.kinematics().pose(0));
        for e in again.skeleton.joint_indices() {
            let (a, b) = (tpose.positions[e], original.positions[e]);
            assert!(a.distance(b) < 1e-9, "{model:?} {controller:?}: T-pose frame, {}", again.skeleton.joint(e).name);
        }
        // Measured: pd independent 0 moving joints, skeleton 9, constrained 0 (a CMU rig's
        // links open by less than the tolerance: the export stays the original rig), paper 3,
        // torque at 4 substeps 7.
        match (model, controller) {
            (BodyModel::Constrained, ControllerKind::Pd) => assert_eq!(moving_joints(&again), 0, "pd's links stay within the tolerance"),
            (_, ControllerKind::Torque) => moved_by_torque = moving_joints(&again),
            _ => {}
        }
    }
    // The torque figure's links carry its weight and open by millimetres: those joints move.
    assert!(moved_by_torque > 0, "the torque run's opened links get translation channels");
}

/// A root without position channels (bvhio's file turns its root in place) that the torque
/// figure moves off its OFFSET is written as moving too: zero OFFSET, translation channels, and
/// the export within the tolerance of the run.
#[test]
fn a_root_without_position_channels_that_the_run_moves_gets_them() {
    let Some(path) = shared("other/bvhio_root_rotation_only.bvh") else { return };
    let capture = Capture::load(&path, CaptureOptions::default()).unwrap();
    assert!(!capture.bvh.skeleton.joint(0).channels.iter().any(|c| c.is_position()), "the file's root only turns");
    let prepared = PreparedCapture::new(&capture);
    let config = SimConfig { controller: ControllerKind::Torque, frames: Some([0, 119]), ..SimConfig::default() };
    let out = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
    let again = Bvh::parse(simulated_bvh(&capture, &prepared, &out).unwrap().to_bvh_string().as_bytes(), "exported").unwrap();
    let root = again.skeleton.joint(0);
    assert_eq!(root.offset, DVec3::ZERO);
    assert_eq!(root.channels.iter().filter(|c| c.is_position()).count(), 3, "{:?}", root.channels);
    let mm = farthest_from_the_run(&again, &out) * out.info.metres_per_unit * 1000.0;
    assert!(mm <= STRETCH_TOLERANCE_M * 1000.0 + 1e-6, "{mm} mm");
}

/// Joints below the root that carry position channels.
fn moving_joints(bvh: &Bvh) -> usize {
    bvh.skeleton.joints().iter().filter(|j| j.parent.is_some() && j.channels.iter().any(|c| c.is_position())).count()
}

/// World positions of every entry (End Sites included) at every frame of `bvh`, read with
/// position channels under `rule`.
fn read_as(bvh: &Bvh, rule: PositionChannels) -> Vec<Vec<DVec3>> {
    let entries: Vec<usize> = (0..bvh.skeleton.len()).collect();
    Kinematics::new(bvh, rule).positions_of(&entries)
}

/// The largest distance between two readings, frame by frame.
fn largest_gap(a: &[Vec<DVec3>], b: &[Vec<DVec3>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| p.distance(*q))).fold(0.0, f64::max)
}

/// Simulates `frames` of the capture at `path` with `model`, exports, parses the text back, and
/// checks that the `replace` and `add` readings agree within 1e-6 units and that the export
/// reproduces the simulation; returns how far apart the two readings of the original file are.
fn export_reads_the_same_both_ways(path: &std::path::Path, model: BodyModel, frames: Option<[usize; 2]>) -> f64 {
    let name = path.display();
    let capture = Capture::load(path, CaptureOptions::default()).unwrap();
    let prepared = PreparedCapture::new(&capture);
    let config = SimConfig { model, frames, ..SimConfig::default() };
    let out = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
    assert!(!out.metrics.diverged, "{name} {model:?}");
    let exported = Bvh::parse(simulated_bvh(&capture, &prepared, &out).unwrap().to_bvh_string().as_bytes(), "exported").unwrap();
    // The hierarchy is the original's, and so are the rotation channels, in their order.
    let (old, new) = (&capture.bvh.skeleton, &exported.skeleton);
    assert_eq!(old.len(), new.len(), "{name}");
    for (a, b) in old.joints().iter().zip(new.joints()) {
        assert_eq!((&a.name, a.kind, a.parent), (&b.name, b.kind, b.parent), "{name}");
        let rotations = |j: &mocapsim_bvh::Joint| j.channels.iter().copied().filter(|c| c.is_rotation()).collect::<Vec<_>>();
        assert_eq!(rotations(a), rotations(b), "{name}: {}", a.name);
        if a.is_end_site() {
            assert_eq!(a.offset, b.offset, "{name}: {}", old.display_name(0));
        }
        // A joint with position channels has no OFFSET on their axes.
        for c in b.channels.iter().filter(|c| c.is_position()) {
            assert_eq!(b.offset[c.axis().index()], 0.0, "{name}: {} has an OFFSET under its position channels", b.name);
        }
    }
    for root in new.roots() {
        assert_eq!(new.joint(root).offset, DVec3::ZERO, "{name}: root OFFSET");
    }
    assert_eq!(exported.motion.frame_time(), capture.bvh.motion.frame_time(), "{name}");
    let replaced = read_as(&exported, PositionChannels::Replace);
    let added = read_as(&exported, PositionChannels::Add);
    let gap = largest_gap(&replaced, &added);
    // Zero as measured; 1e-6 units leaves only floating-point rounding in the two readings.
    assert!(gap <= 1e-6, "{name} {model:?}: the export reads {gap} units apart under replace and add");
    // And what both read is the simulation (frame k of the run is exported frame k, after the
    // T-pose frame when one is kept).
    let again = Capture::from_bvh(exported.clone(), CaptureOptions { tpose: TPosePolicy::Keep, ..CaptureOptions::default() });
    let shift = usize::from(capture.tpose_dropped() && out.frames.first() == Some(&capture.first_frame));
    assert_eq!(exported.motion.frame_count(), out.frames.len() + shift, "{name}");
    let joints: Vec<usize> = new.joint_indices().collect();
    let mut worst: f64 = 0.0;
    for (k, simulated) in out.positions.iter().enumerate() {
        let pose = again.kinematics().pose(k + shift);
        for (j, &e) in joints.iter().enumerate() {
            worst = worst.max(pose.positions[e].distance(simulated[j]));
        }
    }
    // Within the exact export's tolerance (joints it cannot place with rotations translate).
    let mm = worst * out.info.metres_per_unit * 1000.0;
    assert!(mm <= STRETCH_TOLERANCE_M * 1000.0 + 1e-6, "{name} {model:?}: the export is {mm} mm from the simulation");
    largest_gap(&read_as(&capture.bvh, PositionChannels::Replace), &read_as(&capture.bvh, PositionChannels::Add))
}

#[test]
fn exports_read_the_same_under_replace_and_add() {
    let cmu = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/bvh/141_02.bvh");
    for model in [BodyModel::Independent, BodyModel::Constrained] {
        // A CMU root has a zero OFFSET: its own file already reads the same both ways (0 as
        // measured; 1e-9 units is rounding).
        assert!(export_reads_the_same_both_ways(&cmu, model, None) <= 1e-9);
        // A Blender-style rig: the root's channels are deltas over a 0.718 m OFFSET, its
        // 6-channel children repeat their OFFSETs; the file itself reads up to 1.12 m apart.
        if let Some(rigify) = shared("other/bvhtools_test3.bvh") {
            assert!(export_reads_the_same_both_ways(&rigify, model, Some([1000, 1119])) > 0.5);
        }
        // MotionBuilder: an absolute root over a non-zero OFFSET; added twice, the file reads
        // 157 units (cm) apart.
        if let Some(motionbuilder) = shared("other/mass_walk.bvh") {
            assert!(export_reads_the_same_both_ways(&motionbuilder, model, None) > 10.0);
        }
    }
}

/// A capture whose values no body can take (the `simulate` fuzz target's first find: a root
/// at −4.6e296 units, finite in the file, beyond f32 in the simulation, exported as `NaN`
/// channels that no reader parses): the run diverges at its first frame, and the export says
/// why instead of writing a file.
#[test]
fn a_capture_beyond_what_a_body_can_take_diverges_at_once_and_exports_nothing() {
    let row = ["-4.603603778197188e296"; 6].join(" ");
    let text = format!(
        "HIERARCHY\nROOT Spine\n{{\nOFFSET 7.8 -2.7 -0.5\nCHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation\n}}\n\
         MOTION\nFrames: 3\nFrame Time: 0.008333333333333333\n{row}\n{row}\n{row}\n"
    );
    let capture = Capture::from_bvh(Bvh::parse(text.as_bytes(), "huge.bvh").unwrap(), CaptureOptions::default());
    let prepared = PreparedCapture::new(&capture);
    let out = run(&prepared, &SimConfig::default(), Record { poses: true, ..Record::default() }).unwrap();
    assert!(out.metrics.diverged);
    assert_eq!(out.metrics.diverged_at_frame, Some(out.frames[0]));
    let err = simulated_bvh(&capture, &prepared, &out).unwrap_err();
    assert!(err.to_string().contains("not finite"), "{err}");
}

/// Captures 10¹⁴⁶ units across (finite, but far beyond any figure) run, and then leave some
/// angles undefined: the fuzz target found exports with `NaN` rotation channels. An export is
/// now a file our parser reads, or an error that says why.
#[test]
fn an_export_is_readable_or_refused_never_nan() {
    let row = ["3.87096820239183e146"; 15].join(" ");
    let text = format!(
        "HIERARCHY\nROOT RightFoot\n{{\nOFFSET 12.7 10.9 9.7\nCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n\
         JOINT LeftFoot\n{{\nOFFSET -12.2 -12.2 9.4\nCHANNELS 3 Zrotation Xrotation Yrotation\n}}\n\
         JOINT Hips\n{{\nOFFSET 9.3 -0.1 5.7\nCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n}}\n}}\n\
         MOTION\nFrames: 5\nFrame Time: 0.008333333333333333\n{row}\n{row}\n{row}\n{row}\n{row}\n"
    );
    let capture = Capture::from_bvh(Bvh::parse(text.as_bytes(), "far.bvh").unwrap(), CaptureOptions::default());
    let prepared = PreparedCapture::new(&capture);
    let config = SimConfig { kvc: Some(1.46875), ground: false, ..SimConfig::default() };
    let out = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
    match simulated_bvh(&capture, &prepared, &out) {
        Ok(bvh) => {
            let mut bytes = Vec::new();
            mocapsim_bvh::write_bvh(&bvh, &mut bytes).unwrap();
            Bvh::parse(&bytes, "exported.bvh").expect("an export our parser reads");
        }
        Err(e) => assert!(e.to_string().contains("not finite"), "{e}"),
    }
}

/// Under the independent model the joints are free spheres: where one leaves its bone farther
/// than the export's tolerance (jumping_jacks' spheres drift up to 2 mm along theirs), the
/// joint is written with translation channels (zero OFFSET), and the export reproduces every
/// joint within the tolerance; the constrained run of the same file, whose links hold,
/// keeps its rig but for a joint or two; a rigid export of the independent run keeps it too.
#[test]
fn independent_spheres_that_leave_their_bones_are_written_as_moving_joints() {
    let Some(path) = shared("cmu/variants/jumping_jacks_animdrawings_cmu1.bvh") else { return };
    let capture = Capture::load(&path, CaptureOptions::default()).unwrap();
    let prepared = PreparedCapture::new(&capture);
    for model in [BodyModel::Independent, BodyModel::Constrained] {
        let config = SimConfig { model, frames: Some([0, 119]), ..SimConfig::default() };
        let out = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
        let exported = simulated_bvh(&capture, &prepared, &out).unwrap();
        let again = Bvh::parse(exported.to_bvh_string().as_bytes(), "exported").unwrap();
        let worst = farthest_from_the_run(&again, &out);
        let mm = worst * out.info.metres_per_unit * 1000.0;
        assert!(mm <= STRETCH_TOLERANCE_M * 1000.0 + 1e-6, "{model:?}: {mm} mm");
        if model == BodyModel::Independent {
            assert!(moving_joints(&again) > 0, "the drifting spheres get translation channels");
            let rigid = simulated_bvh_with(&capture, &prepared, &out, ExportJoints::Rigid).unwrap();
            assert_eq!(moving_joints(&rigid), 0, "a rigid export keeps every OFFSET");
        } else {
            // Measured: 1 joint of 28 (the independent run: 1 too, the rigid export 0).
            assert!(moving_joints(&again) <= 2, "links hold all but a joint or two on the rig: {} moving", moving_joints(&again));
        }
    }
}
