//! Exported BVH reproduces the simulated motion: parse it back, run forward kinematics, and
//! the joint positions match the simulated ones for every body model; the hierarchy, channel
//! order and frame time are the original's, and frame numbers line up.

use mocapsim_bvh::{Bvh, Capture, CaptureOptions, Kinematics, PositionChannels};
use mocapsim_sim::export::simulated_bvh;
use mocapsim_sim::{run, BodyModel, PreparedCapture, Record, SimConfig};

#[test]
fn exported_motion_reproduces_the_simulated_positions() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
    let capture = Capture::load(path, CaptureOptions::default()).unwrap();
    let prepared = PreparedCapture::new(&capture);
    for model in [BodyModel::Independent, BodyModel::Skeleton, BodyModel::Constrained] {
        // Under-controlling only makes sense with links: an uncontrolled sphere or capsule on its
        // own simply falls, and no skeleton reaches it.
        let uncontrolled = if model == BodyModel::Constrained { vec!["LeftHand".into()] } else { Vec::new() };
        let config = SimConfig { model, uncontrolled, ..SimConfig::default() };
        let out = run(&prepared, &config, Record { poses: true, ..Record::default() }).unwrap();
        let exported = simulated_bvh(&capture, &prepared, &out).unwrap();
        let again = Bvh::parse(exported.to_bvh_string().as_bytes(), "exported").unwrap();
        assert_eq!(again.skeleton, capture.bvh.skeleton);
        assert_eq!(again.motion.frame_time(), capture.bvh.motion.frame_time());
        assert_eq!(again.motion.frame_count(), capture.bvh.motion.frame_count(), "T-pose kept as frame 0");
        let kin = Kinematics::new(&again, PositionChannels::Auto);
        let joints: Vec<usize> = again.skeleton.joint_indices().collect();
        let mut worst: f64 = 0.0;
        for (k, &frame) in out.frames.iter().enumerate() {
            let pose = kin.pose(frame);
            for (j, &e) in joints.iter().enumerate() {
                worst = worst.max(pose.positions[e].distance(out.positions[k][j]));
            }
        }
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
        assert!(mm < 0.5 + 2.0 * defect_mm, "{model:?}: exported FK is {mm} mm from the simulation (its own joint defects reach {defect_mm} mm)");
        if model != BodyModel::Skeleton {
            assert!(mm < 1.0, "{model:?}: {mm} mm");
        }
    }
}
