//! Every real capture we have parses (or, for the malformed ones, fails with a located error),
//! and its frame, joint and channel counts match the independent survey in `SOURCES.md`.
//! Guards against the parser silently dropping a last frame (files without a final newline),
//! miscounting End Sites, or panicking on broken input.

mod shared_data;

use mocapsim_bvh::{Axis, Bvh, Kinematics, PositionChannels, detect_tpose, guess_units, guess_up_axis};
use shared_data::{bvh_files, shared_bvh_dir};
use std::collections::BTreeMap;
use std::path::Path;

/// One row of a SOURCES.md table: frames, joints, End Sites, channels.
#[derive(Debug)]
struct Survey {
    frames: Option<usize>,
    joints: usize,
    end_sites: usize,
    channels: usize,
}

fn parse_survey(dir: &Path) -> BTreeMap<String, Survey> {
    let text = std::fs::read_to_string(dir.join("SOURCES.md")).expect("SOURCES.md");
    let mut rows = BTreeMap::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 7 || !cells[1].starts_with('`') {
            continue;
        }
        let path = cells[1].trim_matches('`').to_string();
        let frames = cells[2].parse().ok();
        let mut js = cells[4].split('/').map(|s| s.trim().parse::<usize>());
        let (Some(Ok(joints)), Some(Ok(end_sites))) = (js.next(), js.next()) else { continue };
        let Ok(channels) = cells[5].parse() else { continue };
        rows.insert(path, Survey { frames, joints, end_sites, channels });
    }
    rows
}

fn relative(dir: &Path, path: &Path) -> String {
    path.strip_prefix(dir).unwrap().to_string_lossy().replace('\\', "/")
}

#[test]
fn every_well_formed_file_parses_and_matches_the_survey() {
    let Some(dir) = shared_bvh_dir() else { return };
    let survey = parse_survey(&dir);
    let files: Vec<_> = bvh_files(&dir).into_iter().filter(|p| !relative(&dir, p).starts_with("malformed/")).collect();
    assert!(files.len() >= 30, "expected the whole collection, found {} files", files.len());
    for path in files {
        let rel = relative(&dir, &path);
        let bvh = Bvh::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
        let row = survey.get(&rel).unwrap_or_else(|| panic!("{rel} is not in SOURCES.md"));
        let joints = bvh.skeleton.joint_indices().count();
        let ends = bvh.skeleton.end_site_indices().count();
        assert_eq!(Some(bvh.motion.frame_count()), row.frames, "{rel}: frames");
        assert_eq!((joints, ends), (row.joints, row.end_sites), "{rel}: joints / End Sites");
        assert_eq!(bvh.skeleton.channel_count(), row.channels, "{rel}: channels");
        // FK yields finite positions everywhere.
        let kin = Kinematics::new(&bvh, PositionChannels::Auto);
        let last = bvh.motion.frame_count().saturating_sub(1);
        assert!(kin.pose(last).positions.iter().all(|p| p.is_finite()), "{rel}");
    }
}

#[test]
fn every_malformed_file_is_a_located_error() {
    let Some(dir) = shared_bvh_dir() else { return };
    let files = bvh_files(&dir.join("malformed"));
    assert!(!files.is_empty());
    for path in files {
        let err = Bvh::from_path(&path).expect_err(&path.display().to_string());
        let parse = err.as_parse().expect("a parse error, not I/O");
        let shown = err.to_string();
        assert!(shown.starts_with(&format!("{}:{}:{}: expected ", path.display(), parse.line, parse.column)), "{shown}");
        assert!(parse.line >= 1 && parse.column >= 1);
    }
}

#[test]
fn malformed_files_fail_for_their_documented_reason() {
    let Some(dir) = shared_bvh_dir() else { return };
    let m = dir.join("malformed");
    let msg = |f: &str| Bvh::from_path(m.join(f)).unwrap_err().to_string();
    assert!(msg("assimp_Boxing_Toes_frame_count_off_by_one.bvh").contains("expected end of file after 3069 frames"));
    assert!(msg("avatar_Sequence_A7_SA02_declares_992_frames_has_1.bvh").contains("found end of file after 1 frames"));
    assert!(msg("bvhio_a_motion_only_no_hierarchy.bvh").contains(":1:1: expected HIERARCHY"));
    assert!(msg("bvhio_bar_header_only_no_frames.bvh").contains("expected 3066 frames"));
}

#[test]
fn every_real_file_round_trips_bit_for_bit() {
    let Some(dir) = shared_bvh_dir() else { return };
    for path in bvh_files(&dir).into_iter().filter(|p| !relative(&dir, p).starts_with("malformed/")) {
        let bvh = Bvh::from_path(&path).unwrap();
        let again = Bvh::parse(bvh.to_bvh_string().as_bytes(), "rewritten").unwrap();
        assert_eq!(again.skeleton, bvh.skeleton, "{}", path.display());
        let bits = |b: &Bvh| b.motion.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&again), bits(&bvh), "{}", path.display());
        assert_eq!(again.motion.frame_time().to_bits(), bvh.motion.frame_time().to_bits());
    }
}

#[test]
fn cmu_t_pose_is_detected_and_re_exports_are_not() {
    let Some(dir) = shared_bvh_dir() else { return };
    for f in ["cmu/01_01.bvh", "cmu/01_14.bvh", "cmu/02_01.bvh", "cmu/12_01.bvh", "cmu/141_02.bvh"] {
        let bvh = Bvh::from_path(dir.join(f)).unwrap();
        let check = detect_tpose(&Kinematics::new(&bvh, PositionChannels::Auto));
        assert!(check.detected && check.integer_angles, "{f}: {check:?}");
    }
    for path in bvh_files(&dir) {
        let rel = relative(&dir, &path);
        if rel.starts_with("malformed/") || rel.starts_with("cmu/") && !rel.starts_with("cmu/variants/") {
            continue;
        }
        let bvh = Bvh::from_path(&path).unwrap();
        let check = detect_tpose(&Kinematics::new(&bvh, PositionChannels::Auto));
        // The cgspeed Daz-friendly conversions keep the T-pose frame (converted, so not integers).
        let expect = rel.ends_with("_daz.bvh");
        assert_eq!(check.detected, expect, "{rel}: {check:?}");
    }
}

#[test]
fn up_axis_and_units_are_guessed_for_known_files() {
    let Some(dir) = shared_bvh_dir() else { return };
    let guess = |f: &str| {
        let bvh = Bvh::from_path(dir.join(f)).unwrap();
        let kin = Kinematics::new(&bvh, PositionChannels::Auto);
        let up = guess_up_axis(&kin);
        (up, guess_units(&kin, up))
    };
    let (up, units) = guess("cmu/01_01.bvh");
    assert_eq!(up.axis, Axis::Y);
    assert!(!up.negative);
    assert_eq!(units.metres_per_unit, 0.056444, "{units:?}");
    // Its OFFSETs look Z-up, but the root rotation stands the figure up along +Y in the world.
    let (up, units) = guess("cmu/variants/002_03_iclone_ccbase.bvh");
    assert_eq!((up.axis, up.negative), (Axis::Y, false));
    assert_eq!(units.unit, "centimetres");
    let (up, _) = guess("other/pybvh_bvh_test1.bvh");
    assert_eq!((up.axis, up.negative), (Axis::Z, false));
    let (up, units) = guess("other/bvhtools_test3.bvh");
    assert_eq!(up.axis, Axis::Y);
    assert_eq!(units.unit, "metres");
    let (_, units) = guess("other/mass_walk.bvh");
    assert_eq!(units.unit, "centimetres");
}

#[test]
fn auto_position_channels_read_each_exporter_the_way_that_makes_sense() {
    let Some(dir) = shared_bvh_dir() else { return };
    let rules = |f: &str| {
        let bvh = Bvh::from_path(dir.join(f)).unwrap();
        let kin = Kinematics::new(&bvh, PositionChannels::Auto);
        let names = bvh.skeleton.joint_indices().filter_map(|i| kin.position_rule(i).map(|r| (bvh.skeleton.joint(i).name.clone(), r)));
        names.collect::<BTreeMap<_, _>>()
    };
    // MotionBuilder-style: absolute root translation (adding it to the OFFSET floats the figure).
    assert_eq!(rules("other/mass_walk.bvh")["Character1_Hips"], PositionChannels::Replace);
    // Blender-rig: the root's channels are deltas over its OFFSET, the 6-channel children repeat theirs.
    let blender = rules("other/bvhtools_test3.bvh");
    assert_eq!(blender["pelvis"], PositionChannels::Add);
    assert_eq!(blender["neck"], PositionChannels::Replace);
    // DAZ: zero root channels under a 1 m OFFSET.
    assert_eq!(rules("other/bvhfilesjl_DAZ3D.bvh")["hip"], PositionChannels::Add);
}

#[test]
fn files_without_a_final_newline_keep_their_last_frame() {
    let Some(dir) = shared_bvh_dir() else { return };
    for (f, frames) in [("cmu/variants/pfnn_hierarchy_fairmotion.bvh", 60), ("other/pybvh_bvh_test2.bvh", 61), ("other/pybvh_bvh_test3.bvh", 100)] {
        let bytes = std::fs::read(dir.join(f)).unwrap();
        assert!(!bytes.ends_with(b"\n"), "{f} should end without a newline");
        assert_eq!(Bvh::from_path(dir.join(f)).unwrap().motion.frame_count(), frames, "{f}");
    }
}
