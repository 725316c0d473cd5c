//! One rigid body per joint that has children: the bones leaving one joint at non-zero
//! offsets (a chest with its neck and both collars) are one compound body, because one BVH
//! rotation turns them all; CMU rigs, which branch only through zero-length bones, keep a body
//! per bone.

use glam::DQuat;
use mocapsim_bvh::{Bvh, Capture, CaptureOptions};
use mocapsim_sim::{BodyModel, BodyPlan, BodyShape, ControllerKind, PreparedCapture, Record, RunSetup, SimConfig, run};

/// A DAZ-style rig in centimetres: hips → spine → chest, and the chest branching at non-zero
/// offsets into neck → head and two collars → upper arms. The chest and spine turn over the
/// frames, so the chest's three bones sweep together.
fn branching_rig() -> PreparedCapture {
    let mut text = String::from(
        "HIERARCHY
ROOT hip
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT abdomen
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT chest
    {
      OFFSET 0 20 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT neck
      {
        OFFSET 0 25 -2
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT head
        {
          OFFSET 0 10 1
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 0 15 0
          }
        }
      }
      JOINT lCollar
      {
        OFFSET 4 20 -1
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT lShldr
        {
          OFFSET 15 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 28 0 0
          }
        }
      }
      JOINT rCollar
      {
        OFFSET -4 20 -1
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT rShldr
        {
          OFFSET -15 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET -28 0 0
          }
        }
      }
    }
  }
}
MOTION
Frames: 60
Frame Time: 0.0333333
",
    );
    for f in 0..60 {
        let t = f as f64 / 30.0;
        let chest = 25.0 * (2.0 * t).sin();
        let spine = 10.0 * (3.0 * t).cos();
        let arm = 30.0 * (4.0 * t).sin();
        text.push_str(&format!(
            "{:.4} 95 {:.4} 0 0 {:.4}  {spine:.4} 0 0  {chest:.4} {:.4} 0  0 5 0  0 0 0  0 0 {arm:.4}  0 0 {arm:.4}  0 0 0  0 0 {:.4}\n",
            20.0 * t,
            3.0 * t,
            5.0 * t,
            0.5 * chest,
            -arm
        ));
    }
    let bvh = Bvh::parse(text.as_bytes(), "branching.bvh").expect("the test rig parses");
    PreparedCapture::new(&Capture::from_bvh(bvh, CaptureOptions::default()))
}

fn cmu_fixture() -> PreparedCapture {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/02_01.bvh");
    PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap())
}

fn plan(capture: &PreparedCapture, config: &SimConfig) -> BodyPlan {
    BodyPlan::new(capture, &RunSetup::new(config, capture).unwrap()).unwrap()
}

fn joint(capture: &PreparedCapture, name: &str) -> usize {
    capture.names.iter().position(|n| n == name).unwrap()
}

#[test]
fn the_bones_leaving_one_joint_are_one_body() {
    let rig = branching_rig();
    let p = plan(&rig, &SimConfig::default());
    // The hips (a sphere carrying the bone to `abdomen`), the bone abdomen → chest, the chest's
    // compound (neck, lCollar, rCollar), head, lShldr, rShldr.
    assert_eq!(p.bodies.len(), 6, "{:#?}", p.bodies);
    let hips = p.root_body().unwrap();
    assert_eq!(p.bodies[hips].branches.iter().map(|b| rig.names[b.joint].as_str()).collect::<Vec<_>>(), ["abdomen"]);
    assert_eq!(p.reference[joint(&rig, "abdomen")].body, hips);
    let chest = p.body_of_joint[joint(&rig, "neck")].unwrap();
    for name in ["lCollar", "rCollar"] {
        assert_eq!(p.body_of_joint[joint(&rig, name)], Some(chest), "{name} shares the chest's body");
        assert_eq!(p.reference[joint(&rig, name)].body, chest);
    }
    let body = &p.bodies[chest];
    assert_eq!(body.base, Some(joint(&rig, "chest")));
    assert_eq!(body.branches.iter().map(|b| rig.names[b.joint].as_str()).collect::<Vec<_>>(), ["lCollar", "rCollar"]);
    // Each branch ends where the capture's offset puts its joint from the chest's point (−half).
    let BodyShape::Capsule { half, .. } = body.shape else { panic!("a compound is built on a capsule") };
    let scale = RunSetup::new(&SimConfig::default(), &rig).unwrap().space.scale;
    for br in &body.branches {
        let offset = (rig.bone_offset[br.joint] * scale).as_vec3();
        assert!((br.end - (-half + offset)).length() < 1e-6, "{:?}", br);
    }
    // A link per body, not per bone: the chest has one link (at `chest`), and each collar's
    // arm links to the compound at the collar's point.
    let links_at_chest = p.links.iter().filter(|l| l.joint == joint(&rig, "chest")).count();
    assert_eq!(links_at_chest, 1);
    assert_eq!(p.links.len(), p.bodies.len() - 1);
    let arm = p.links.iter().find(|l| l.joint == joint(&rig, "lCollar")).unwrap();
    assert_eq!(arm.parent, chest);
    assert_eq!(arm.parent_anchor, p.reference[joint(&rig, "lCollar")].local);
    // Every bone keeps its own default mass: the figure weighs what it did with a body per bone.
    assert_eq!(body.mass(), 3.0);
}

#[test]
fn a_compounds_centre_of_mass_is_its_bones() {
    let rig = branching_rig();
    let p = plan(&rig, &SimConfig::default());
    let body = &p.bodies[p.body_of_joint[joint(&rig, "neck")].unwrap()];
    let BodyShape::Capsule { half, .. } = body.shape else { panic!() };
    // Three 1 kg bones from the chest's point (−half): their midpoints, averaged.
    let mid = |end: glam::Vec3| (end - half) * 0.5;
    let expected = (mid(half) + body.branches.iter().map(|b| mid(b.end)).sum::<glam::Vec3>()) / 3.0;
    assert!((body.local_com() - expected).length() < 1e-6, "{} vs {expected}", body.local_com());
    let weights = body.base_weight() + body.tip_weight() + body.branches.iter().map(|b| body.branch_weight(b)).sum::<f64>();
    assert!((weights - 1.0).abs() < 1e-12);
}

#[test]
fn a_compound_turns_its_bones_together_as_the_capture_does() {
    let rig = branching_rig();
    for model in [BodyModel::Skeleton, BodyModel::Constrained] {
        let config = SimConfig { model, ..SimConfig::default() };
        let out = run(&rig, &config, Record { poses: true, ..Record::default() }).unwrap();
        assert!(!out.metrics.diverged, "{model:?}");
        assert!(out.metrics.mpjpe_mm < 1.0, "{model:?}: {} mm", out.metrics.mpjpe_mm);
        // Every body of the capture is rigid, so the compound's one rotation reproduces all
        // three of the chest's child joints, frame by frame.
        let chest = joint(&rig, "chest");
        for (k, poses) in out.poses.iter().enumerate() {
            let body = poses.iter().find(|b| b.base == Some(chest)).unwrap();
            assert_eq!(body.branches.len(), 2);
            let base = body.origin - body.rotation * body.half;
            for &(j, end) in &body.branches {
                let drawn = body.origin + body.rotation * end;
                let simulated = out.positions[k][j];
                assert!(drawn.distance(simulated) < 1e-3, "frame {k}: {} at {drawn} vs {simulated}", rig.names[j]);
                // The bone's length is the capture's: nothing stretches it.
                let rest = rig.bone_offset[j].length();
                assert!(((drawn - base).length() - rest).abs() < 1e-3, "{}", rig.names[j]);
            }
            let q: DQuat = body.rotation;
            assert!(q.is_normalized());
        }
    }
}

#[test]
fn a_branch_cannot_be_left_limp_or_scaled_alone() {
    let rig = branching_rig();
    let e = run(&rig, &SimConfig { uncontrolled: vec!["lCollar".into()], ..SimConfig::default() }, Record::default()).unwrap_err().to_string();
    assert!(e.contains("`lCollar` has no body of its own") && e.contains("`neck`") && e.contains("`chest`"), "{e}");
    // Naming every bone of the compound leaves the whole body limp.
    let limp = SimConfig { uncontrolled: vec!["neck".into(), "lCollar".into(), "rCollar".into()], ..SimConfig::default() };
    let p = plan(&rig, &limp);
    assert!(!p.bodies[p.body_of_joint[joint(&rig, "neck")].unwrap()].controlled);
    let scaled = SimConfig { scale: vec![mocapsim_sim::KvScale { joint: "rCollar".into(), kv: 1.5, frames: None }], ..SimConfig::default() };
    let e = run(&rig, &scaled, Record::default()).unwrap_err().to_string();
    assert!(e.contains("`rCollar` has no body of its own") && e.contains("name `neck` instead"), "{e}");
}

#[test]
fn a_branchs_mass_and_the_torque_split_count_per_bone() {
    let rig = branching_rig();
    let heavy = SimConfig { masses: [("lCollar".to_string(), 4.0)].into(), ..SimConfig::default() };
    let p = plan(&rig, &heavy);
    let body = &p.bodies[p.body_of_joint[joint(&rig, "neck")].unwrap()];
    assert_eq!(body.mass(), 6.0);
    // Under `torque`, the figure's mass is shared bone by bone, so it adds up to the figure's.
    let torque = SimConfig { controller: ControllerKind::Torque, ..SimConfig::default() };
    let setup = RunSetup::new(&torque, &rig).unwrap();
    let p = BodyPlan::new(&rig, &setup).unwrap();
    let total: f64 = p.bodies.iter().map(|b| b.mass()).sum();
    let figure = setup.torque.as_ref().unwrap().body_mass;
    assert!((total - figure).abs() < 1e-6 * figure, "{total} vs {figure}");
}

#[test]
fn cmu_rigs_keep_a_body_per_bone() {
    let cmu = cmu_fixture();
    for model in [BodyModel::Skeleton, BodyModel::Constrained] {
        let p = plan(&cmu, &SimConfig { model, ..SimConfig::default() });
        assert!(p.bodies.iter().all(|b| b.branches.is_empty()), "{model:?}: CMU branches through zero-length bones only");
        // A sphere at the root, a capsule for each of CMU's 20 bones of non-zero length.
        assert_eq!(p.bodies.len(), 21, "{model:?}");
    }
}
