//! `simulate --out result.glb` (or `.gltf`) writes the simulated motion as glTF 2.0 that the
//! Khronos validator accepts without errors or warnings, with one node per joint and one
//! animation over the simulated frames, whose joints, played back with the `gltf` crate, are
//! where `--positions-out` has the simulated ones. (The writer's own tests compare its animated
//! joints with the BVH's forward kinematics; the BVH export tests compare those with the
//! simulated positions.)

mod common;
#[path = "../crates/gltf/tests/common/playback.rs"]
mod playback;
use common::{assert_gltf_valid, fixture, gltf_validator, mocapsim, stderr};
use glam::DVec3;
use mocapsim::bvh::UpAxis;
use mocapsim::gltf::AxisConversion;
use std::collections::HashMap;

#[test]
fn simulate_writes_glb_and_gltf_that_the_validator_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("run.glb");
    let gltf = dir.path().join("run.gltf");
    for out in [&glb, &gltf] {
        let o = mocapsim(["simulate", fixture("141_02.bvh").to_str().unwrap(), "--frames", "1:60", "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let bytes = std::fs::read(&glb).unwrap();
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize, bytes.len());
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&gltf).unwrap()).unwrap();
    let names: Vec<&str> = json["nodes"].as_array().unwrap().iter().filter_map(|n| n["name"].as_str()).collect();
    assert!(names.contains(&"Hips") && names.contains(&"LeftToeBase"), "{names:?}");
    let anim = &json["animations"][0];
    let times = &json["accessors"][anim["samplers"][0]["input"].as_u64().unwrap() as usize];
    // Frames 1..=60 simulated: 60 keys from t = 0 over 59 frame times of 1/60 s.
    assert_eq!(times["count"], 60);
    assert!((times["max"][0].as_f64().unwrap() - 59.0 / 60.0).abs() < 1e-3, "{times}");
    if let Some(v) = gltf_validator() {
        assert_gltf_valid(&v, &glb);
        assert_gltf_valid(&v, &gltf);
    }
}

/// A torque run's links open by millimetres under the figure's weight (here at 4 substeps a
/// frame, a quarter of its default physics rate, where they open past the export's tolerance),
/// so its export moves those joints: their nodes get translation channels beside the root's. Played back as a reader
/// plays it (the `gltf` crate, LINEAR keys, node transforms composed down the tree), every joint
/// is within 1 mm of the simulated one at every frame, in glTF's metres and +Y up; and the
/// validator accepts the file.
#[test]
fn a_torque_export_plays_back_where_the_simulation_is() {
    let dir = tempfile::tempdir().unwrap();
    let (glb, csv) = (dir.path().join("torque.glb"), dir.path().join("sim.csv"));
    let capture = fixture("141_02.bvh");
    let file = capture.to_str().unwrap();
    let o = mocapsim([
        "simulate",
        file,
        "--controller",
        "torque",
        "--frames",
        "1:60",
        "--substeps",
        "4",
        "--out",
        glb.to_str().unwrap(),
        "--positions-out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let info: serde_json::Value = serde_json::from_slice(&mocapsim(["info", file, "--json"]).stdout).unwrap();
    let up: UpAxis = info["up_axis"].as_str().unwrap().parse().unwrap();
    let axes = AxisConversion::new(info["units"]["metres_per_unit"].as_f64().unwrap(), up);

    let gltf = gltf::Gltf::from_slice(&std::fs::read(&glb).unwrap()).expect("the gltf crate reads the GLB");
    let blob = gltf.blob.clone().expect("a BIN chunk");
    let doc = &gltf.document;
    let tracks = playback::read_tracks(doc, &blob);
    let translated = tracks.iter().filter(|t| t.translation.is_some()).count();
    assert!(translated > 1, "nodes with translation tracks: {translated}");
    let node_of: HashMap<&str, usize> = doc.nodes().filter_map(|n| n.name().map(|name| (name, n.index()))).collect();
    let times = tracks.iter().find_map(|t| t.rotation.as_ref()).unwrap().0.clone();

    let text = std::fs::read_to_string(&csv).unwrap();
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let frame: usize = f[0].parse().unwrap();
        let simulated = DVec3::new(f[3].parse().unwrap(), f[4].parse().unwrap(), f[5].parse().unwrap());
        // Frame 1 is the first key, at t = 0.
        let played = playback::world_positions(doc, &tracks, times[frame - 1]);
        let node = node_of[f[2]];
        worst = worst.max(played[node].distance(axes.point(simulated)));
        compared += 1;
    }
    assert_eq!(compared, 60 * 31, "every joint of every simulated frame");
    eprintln!("played back within {:.4} mm", worst * 1000.0);
    assert!(worst <= 1e-3, "played back {:.3} mm from the simulation", worst * 1000.0);
    if let Some(v) = gltf_validator() {
        assert_gltf_valid(&v, &glb);
    }
}
