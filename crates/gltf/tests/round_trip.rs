//! Why this exists: the export is only right if a glTF reader, playing the animation, puts every
//! joint where the BVH forward kinematics does. These tests read the GLB back with the `gltf`
//! crate, sample each channel at its keyframe times, compose the node transforms down the tree,
//! and compare every joint's world position with the bvh crate's FK converted to metres and
//! +Y up (within 1 mm), on the bundled CMU capture and on Z-up captures from the shared
//! collection.

mod common;
#[path = "common/playback.rs"]
mod playback;
use playback::{read_tracks, world_positions};

use gltf::animation::Interpolation;
use mocapsim_bvh::{Capture, UpAxis};
use mocapsim_gltf::{AxisConversion, GltfOptions, gltf_from_bvh};

/// Exports `capture` with `opts`, reads the GLB back and checks every joint at every frame.
fn check_round_trip(name: &str, capture: &Capture, opts: &GltfOptions) {
    let kin = capture.kinematics();
    let exported = gltf_from_bvh(&kin, opts).unwrap_or_else(|e| panic!("{name}: {e}"));
    let glb = exported.to_glb();
    let gltf = gltf::Gltf::from_slice(&glb).unwrap_or_else(|e| panic!("{name}: the gltf crate rejects the GLB: {e}"));
    let blob = gltf.blob.clone().expect("a BIN chunk");
    let doc = &gltf.document;
    let skeleton = &capture.bvh.skeleton;
    assert_eq!(doc.nodes().len(), skeleton.len(), "{name}: one node per entry");
    for node in doc.nodes() {
        assert_eq!(node.name(), Some(skeleton.display_name(node.index()).as_str()), "{name}: node names are joint names");
        let children: Vec<usize> = node.children().map(|c| c.index()).collect();
        assert_eq!(children, skeleton.children(node.index()).collect::<Vec<_>>(), "{name}: the tree mirrors the hierarchy");
    }
    let roots: Vec<usize> = doc.default_scene().unwrap().nodes().map(|n| n.index()).collect();
    assert_eq!(roots, skeleton.roots().collect::<Vec<_>>());

    let animation = doc.animations().next().expect("one animation");
    for channel in animation.channels() {
        assert_eq!(channel.sampler().interpolation(), Interpolation::Linear);
    }
    let tracks = read_tracks(doc, &blob);
    for i in skeleton.joint_indices() {
        assert!(tracks[i].rotation.is_some(), "{name}: joint {i} has a rotation track");
        let moves = skeleton.joint(i).parent.is_none() || kin.position_rule(i).is_some();
        assert_eq!(tracks[i].translation.is_some(), moves, "{name}: translation tracks for roots and moving joints only");
    }
    for i in skeleton.end_site_indices() {
        assert!(tracks[i].rotation.is_none() && tracks[i].translation.is_none());
    }

    let frames = opts.frames.clone().unwrap_or(0..capture.bvh.motion.frame_count());
    let times = tracks[roots[0]].rotation.as_ref().unwrap().0.clone();
    assert_eq!(times.len(), frames.len(), "{name}: a key per exported frame");
    let conv = AxisConversion::new(opts.metres_per_unit, opts.up);
    let mut worst: f64 = 0.0;
    for (k, frame) in frames.enumerate() {
        let expected_t = k as f64 * capture.bvh.motion.frame_time();
        assert!((f64::from(times[k]) - expected_t).abs() < 1e-5, "{name}: key {k} at {} s, not {expected_t} s", times[k]);
        let got = world_positions(doc, &tracks, times[k]);
        let pose = kin.pose(frame);
        for (i, p) in pose.positions.iter().enumerate() {
            let want = conv.point(*p);
            let error = got[i].distance(want);
            worst = worst.max(error);
            assert!(error <= 1e-3, "{name}: frame {frame}, {}: {:?} vs {want:?} ({error} m)", skeleton.display_name(i), got[i]);
        }
    }
    eprintln!("{name}: {} nodes, worst joint error {:.2e} m", skeleton.len(), worst);
}

/// The figure's head is above its feet in glTF's +Y at the first exported frame.
fn check_head_is_up(name: &str, capture: &Capture, opts: &GltfOptions) {
    let sk = &capture.bvh.skeleton;
    let (Some(head), Some(foot)) = (
        sk.joint_indices().find(|&i| sk.joint(i).name.to_ascii_lowercase().contains("head")),
        sk.joint_indices().find(|&i| sk.joint(i).name.to_ascii_lowercase().contains("foot")),
    ) else {
        panic!("{name}: no head or foot joint");
    };
    let conv = AxisConversion::new(opts.metres_per_unit, opts.up);
    let frame = opts.frames.clone().map_or(0, |f| f.start);
    let pose = capture.kinematics().pose(frame);
    let rise = conv.point(pose.positions[head]) - conv.point(pose.positions[foot]);
    assert!(rise.y > 0.5 * rise.length() && rise.y > 0.5, "{name}: head not above feet in +Y: {rise:?}");
}

#[test]
fn cmu_141_02_round_trips() {
    let capture = common::cmu_141_02();
    let opts = common::options(&capture);
    assert_eq!(opts.up, UpAxis::Y);
    assert!((opts.metres_per_unit - 0.056444).abs() < 1e-9, "CMU units: {}", opts.metres_per_unit);
    assert_eq!(opts.frames, Some(1..113), "CMU's T-pose frame is left out");
    check_round_trip("141_02", &capture, &opts);
    check_head_is_up("141_02", &capture, &opts);
    // Every frame, the T-pose included, and a short window.
    check_round_trip("141_02 all", &capture, &GltfOptions { frames: None, ..opts.clone() });
    check_round_trip("141_02 window", &capture, &GltfOptions { frames: Some(40..45), ..opts });
}

#[test]
fn cmu_141_02_round_trips_under_every_up_axis() {
    // The same capture declared with other up axes: the conversion must stay exact whichever
    // rotation it applies (a wrong conjugation shows up as misplaced joints).
    let capture = common::cmu_141_02();
    for up in ["-y", "x", "-x", "z", "-z"] {
        let opts = GltfOptions { up: up.parse().unwrap(), frames: Some(1..20), ..common::options(&capture) };
        check_round_trip(&format!("141_02 as {up} up"), &capture, &opts);
    }
}

#[test]
fn shared_captures_round_trip() {
    for name in common::SHARED {
        let Some(capture) = common::shared(name) else { continue };
        let opts = common::options(&capture);
        if name == common::Z_UP {
            assert_eq!(opts.up, UpAxis::Z, "{name} is a Z-up capture");
        }
        check_round_trip(name, &capture, &opts);
        check_head_is_up(name, &capture, &opts);
    }
}
