//! Why this exists: two things a glTF reader takes on trust are checked here without one. The
//! axis change must be a proper rotation (Z-up and the other ups become +Y with right-handed
//! axes kept, rotations conjugated consistently), and the GLB container must follow the spec's
//! layout (magic, version, total length, padded and aligned chunks and buffer views).

mod common;

use base64::Engine as _;
use glam::{DQuat, DVec3};
use mocapsim_bvh::{Bvh, Kinematics, PositionChannels, UpAxis};
use mocapsim_gltf::{AxisConversion, CHUNK_BIN, CHUNK_JSON, GLB_MAGIC, GltfError, GltfOptions, gltf_from_bvh};

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-12
}

#[test]
fn z_up_becomes_y_up_and_stays_right_handed() {
    let conv = AxisConversion::new(1.0, UpAxis::Z);
    // (x, y, z) Z-up is (x, z, -y) Y-up: a quarter turn about X, not a swap of Y and Z (a mirror).
    assert!(close(conv.point(DVec3::new(1.0, 2.0, 3.0)), DVec3::new(1.0, 3.0, -2.0)));
    let [x, y, z] = [DVec3::X, DVec3::Y, DVec3::Z].map(|v| conv.point(v));
    assert!(close(z, DVec3::Y));
    assert!(close(x.cross(y), z), "right-handed: x × y = z after the change");
}

#[test]
fn every_up_axis_goes_to_plus_y_by_a_proper_rotation() {
    for label in ["x", "-x", "y", "-y", "z", "-z"] {
        let up: UpAxis = label.parse().unwrap();
        let conv = AxisConversion::new(0.5, up);
        assert!(close(conv.point(up.vector()), 0.5 * DVec3::Y), "{label}: up goes to +Y");
        let [x, y, z] = [DVec3::X, DVec3::Y, DVec3::Z].map(|v| conv.point(v) / 0.5);
        assert!((x.cross(y).dot(z) - 1.0).abs() < 1e-12, "{label}: determinant +1 (no mirror)");
        // Rotating then converting equals converting then applying the converted rotation.
        let q = DQuat::from_euler(glam::EulerRot::ZYX, 0.3, -1.1, 2.0);
        let v = DVec3::new(0.2, -0.7, 1.3);
        assert!((conv.point(q * v) - conv.rotation(q) * conv.point(v)).length() < 1e-12, "{label}");
    }
}

/// A Z-up bone 10 cm long, straight up along +Z, turned 90° about +Z in frame 1.
const Z_UP_BONE: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\
    \tJOINT Neck\n\t{\n\t\tOFFSET 10 0 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\
    \t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 0 10\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n\
    0 0 0 0 0 0 0 0 0\n0 0 100 90 0 0 0 0 0\n";

#[test]
fn z_up_export_writes_metres_with_y_up() {
    let bvh = Bvh::parse(Z_UP_BONE.as_bytes(), "z-up").unwrap();
    let opts = GltfOptions { metres_per_unit: 0.01, up: UpAxis::Z, ..GltfOptions::default() };
    let doc = gltf_from_bvh(&Kinematics::new(&bvh, PositionChannels::Auto), &opts).unwrap();
    let nodes = &doc.json().nodes;
    assert_eq!(nodes[1].translation, Some([0.1, 0.0, 0.0]));
    assert_eq!(nodes[2].translation, Some([0.0, 0.1, 0.0]), "the End Site 10 cm up along +Z is 0.1 m up along +Y");
    // A turn about the capture's up (+Z) is a turn about glTF's up (+Y).
    let q = AxisConversion::new(0.01, UpAxis::Z).rotation(DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2));
    assert!(q.abs_diff_eq(DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2), 1e-12));
    assert_eq!(doc.json().meshes.len(), 2, "Hips and Neck carry their bones");
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
}

#[test]
fn glb_layout_follows_the_spec() {
    let capture = common::cmu_141_02();
    let doc = gltf_from_bvh(&capture.kinematics(), &common::options(&capture)).unwrap();
    let glb = doc.to_glb();
    assert_eq!(u32_at(&glb, 0), GLB_MAGIC);
    assert_eq!(&glb[0..4], b"glTF");
    assert_eq!(u32_at(&glb, 4), 2, "container version 2");
    assert_eq!(u32_at(&glb, 8) as usize, glb.len(), "header length is the file length");
    assert_eq!(glb.len() % 4, 0);

    let json_len = u32_at(&glb, 12) as usize;
    assert_eq!(u32_at(&glb, 16), CHUNK_JSON);
    assert_eq!(json_len % 4, 0, "JSON chunk padded to 4 bytes");
    let json = &glb[20..20 + json_len];
    let text = std::str::from_utf8(json).unwrap();
    let end = text.trim_end_matches(' ').len();
    assert!(json_len - end < 4, "at most 3 padding spaces");
    let root: serde_json::Value = serde_json::from_str(&text[..end]).unwrap();

    let bin_at = 20 + json_len;
    let bin_len = u32_at(&glb, bin_at) as usize;
    assert_eq!(u32_at(&glb, bin_at + 4), CHUNK_BIN);
    assert_eq!(bin_len % 4, 0, "BIN chunk padded to 4 bytes");
    assert_eq!(bin_at + 8 + bin_len, glb.len(), "BIN is the last chunk");
    let bin = &glb[bin_at + 8..];
    assert_eq!(bin, doc.bin());
    let buffer_len = root["buffers"][0]["byteLength"].as_u64().unwrap() as usize;
    assert!(buffer_len <= bin_len && bin_len - buffer_len < 4);
    assert!(root["buffers"][0].get("uri").is_none(), "the GLB buffer is the BIN chunk");

    for view in root["bufferViews"].as_array().unwrap() {
        let offset = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        let length = view["byteLength"].as_u64().unwrap() as usize;
        assert_eq!(offset % 4, 0, "buffer view at {offset} is 4-byte aligned");
        assert!(offset + length <= buffer_len);
    }
    let accessors = root["accessors"].as_array().unwrap();
    for mesh in root["meshes"].as_array().unwrap() {
        for primitive in mesh["primitives"].as_array().unwrap() {
            let position = &accessors[primitive["attributes"]["POSITION"].as_u64().unwrap() as usize];
            assert!(position["min"].is_array() && position["max"].is_array(), "POSITION has bounds");
        }
    }
    for sampler in root["animations"][0]["samplers"].as_array().unwrap() {
        let input = &accessors[sampler["input"].as_u64().unwrap() as usize];
        assert_eq!(input["min"][0].as_f64(), Some(0.0), "time starts at 0");
        assert!(input["max"].is_array());
        assert_eq!(sampler["interpolation"], "LINEAR");
    }
}

#[test]
fn gltf_text_embeds_the_same_buffer() {
    let capture = common::cmu_141_02();
    let doc = gltf_from_bvh(&capture.kinematics(), &common::options(&capture)).unwrap();
    let root: serde_json::Value = serde_json::from_str(&doc.to_gltf_json()).unwrap();
    let uri = root["buffers"][0]["uri"].as_str().unwrap();
    let data = uri.strip_prefix("data:application/octet-stream;base64,").expect("a data URI");
    let bytes = base64::engine::general_purpose::STANDARD.decode(data).unwrap();
    assert_eq!(bytes, doc.bin());
}

#[test]
fn bad_options_are_errors() {
    let capture = common::cmu_141_02();
    let kin = capture.kinematics();
    let with = |opts: GltfOptions| gltf_from_bvh(&kin, &opts).unwrap_err();
    assert!(matches!(with(GltfOptions { frames: Some(5..5), ..GltfOptions::default() }), GltfError::Frames { count: 113, .. }));
    assert!(matches!(with(GltfOptions { frames: Some(100..114), ..GltfOptions::default() }), GltfError::Frames { .. }));
    assert!(matches!(with(GltfOptions { metres_per_unit: 0.0, ..GltfOptions::default() }), GltfError::Scale(_)));
    assert!(matches!(with(GltfOptions { body_radius_m: f32::NAN, ..GltfOptions::default() }), GltfError::Radius(_)));
}
