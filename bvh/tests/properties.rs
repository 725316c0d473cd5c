//! Property tests over generated hierarchies and motions: writing then parsing gives back the
//! same hierarchy and bit-identical numbers; forward kinematics keeps bone lengths and agrees
//! with an independent rotation-matrix implementation; no input makes the parser panic.

use glam::{DMat3, DVec3};
use mocapsim_bvh::{Axis, Bvh, Channel, Joint, JointKind, Kinematics, Motion, ParseOptions, PositionChannels, Skeleton, parse};
use proptest::prelude::*;

const ALL_CHANNELS: [Channel; 6] = [
    Channel::Position(Axis::X),
    Channel::Position(Axis::Y),
    Channel::Position(Axis::Z),
    Channel::Rotation(Axis::X),
    Channel::Rotation(Axis::Y),
    Channel::Rotation(Axis::Z),
];

fn finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |v| v.is_finite())
}

fn name() -> impl Strategy<Value = String> {
    "[A-Za-z_][A-Za-z0-9_:.]{0,10}"
}

/// A generated entry before it is placed in depth-first order.
#[derive(Debug, Clone)]
struct Draft {
    parent_pick: usize,
    end_site: bool,
    name: String,
    offset: [f64; 3],
    channels: Vec<Channel>,
}

fn channel_list(rotations_only: bool) -> impl Strategy<Value = Vec<Channel>> {
    let pool: Vec<Channel> = if rotations_only { ALL_CHANNELS[3..].to_vec() } else { ALL_CHANNELS.to_vec() };
    let n = pool.len();
    (Just(pool).prop_shuffle(), 0..=n).prop_map(|(p, k)| p[..k].to_vec())
}

fn draft(rotations_only: bool) -> impl Strategy<Value = Draft> {
    (any::<usize>(), any::<bool>(), name(), [finite(), finite(), finite()], channel_list(rotations_only))
        .prop_map(|(parent_pick, end_site, name, offset, channels)| Draft { parent_pick, end_site, name, offset, channels })
}

/// Places drafts into a tree (entry 0 and a few others become roots) in depth-first order.
fn build_skeleton(drafts: Vec<Draft>, roots: usize, small_offsets: bool) -> Skeleton {
    let n = drafts.len();
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for i in 1..n {
        if i < roots {
            continue;
        }
        let candidates: Vec<usize> = (0..i).filter(|&p| !(drafts[p].end_site && parent[p].is_some())).collect();
        parent[i] = Some(candidates[drafts[i].parent_pick % candidates.len()]);
    }
    let is_end = |i: usize| drafts[i].end_site && parent[i].is_some() && !(0..n).any(|c| parent[c] == Some(i));
    let mut order = Vec::new();
    fn visit(i: usize, parent: &[Option<usize>], order: &mut Vec<usize>) {
        order.push(i);
        for c in 0..parent.len() {
            if parent[c] == Some(i) {
                visit(c, parent, order);
            }
        }
    }
    for r in (0..n).filter(|&i| parent[i].is_none()) {
        visit(r, &parent, &mut order);
    }
    let new_index: Vec<usize> = {
        let mut v = vec![0; n];
        for (k, &i) in order.iter().enumerate() {
            v[i] = k;
        }
        v
    };
    let mut column = 0;
    let joints = order
        .iter()
        .map(|&i| {
            let d = &drafts[i];
            let end = is_end(i);
            let kind = if parent[i].is_none() {
                JointKind::Root
            } else if end {
                JointKind::EndSite
            } else {
                JointKind::Joint
            };
            let channels = if end { Vec::new() } else { d.channels.clone() };
            let offset = if small_offsets { DVec3::from_array(d.offset.map(|v| v % 10.0)) } else { DVec3::from_array(d.offset) };
            let j = Joint { name: d.name.clone(), kind, parent: parent[i].map(|p| new_index[p]), offset, channels, first_channel: column };
            column += j.channels.len();
            j
        })
        .collect();
    Skeleton::new(joints).expect("generated skeleton is consistent")
}

fn bvh_strategy(rotations_only: bool, small: bool) -> impl Strategy<Value = Bvh> {
    (prop::collection::vec(draft(rotations_only), 1..12), 1usize..3, 0usize..5, finite(), any::<u64>()).prop_flat_map(
        move |(drafts, roots, frames, time, _)| {
            let skeleton = build_skeleton(drafts, roots, small);
            let n = skeleton.channel_count() * frames;
            let value = if small { (-720.0..720.0f64).boxed() } else { finite().boxed() };
            let frame_time = if time.abs() > 0.0 { time.abs() } else { 1.0 };
            prop::collection::vec(value, n..=n).prop_map(move |values| {
                let channels = skeleton.channel_count();
                let motion = if channels == 0 { Motion::without_channels(frame_time, 0) } else { Motion::new(frame_time, channels, values).unwrap() };
                Bvh { skeleton: skeleton.clone(), motion }
            })
        },
    )
}

fn bits(v: DVec3) -> [u64; 3] {
    v.to_array().map(f64::to_bits)
}

fn axis_matrix(axis: Axis, degrees: f64) -> DMat3 {
    let a = degrees.to_radians();
    match axis {
        Axis::X => DMat3::from_rotation_x(a),
        Axis::Y => DMat3::from_rotation_y(a),
        Axis::Z => DMat3::from_rotation_z(a),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn write_then_parse_is_lossless(bvh in bvh_strategy(false, false)) {
        let text = bvh.to_bvh_string();
        let again = Bvh::parse(text.as_bytes(), "generated").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(again.skeleton.len(), bvh.skeleton.len());
        for (a, b) in again.skeleton.joints().iter().zip(bvh.skeleton.joints()) {
            prop_assert_eq!(&a.name, &b.name);
            prop_assert_eq!(a.kind, b.kind);
            prop_assert_eq!(a.parent, b.parent);
            prop_assert_eq!(&a.channels, &b.channels);
            prop_assert_eq!(bits(a.offset), bits(b.offset));
        }
        let v = |b: &Bvh| b.motion.values().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(v(&again), v(&bvh));
        prop_assert_eq!(again.motion.frame_time().to_bits(), bvh.motion.frame_time().to_bits());
    }

    #[test]
    fn forward_kinematics_matches_rotation_matrices_and_keeps_bone_lengths(bvh in bvh_strategy(true, true)) {
        let kin = Kinematics::new(&bvh, PositionChannels::Auto);
        for f in 0..bvh.motion.frame_count() {
            let pose = kin.pose(f);
            let row = bvh.motion.frame(f);
            // Independent implementation with matrices.
            let mut world: Vec<(DVec3, DMat3)> = Vec::new();
            for j in bvh.skeleton.joints() {
                let local = j.channels.iter().zip(&row[j.channel_columns()]).fold(DMat3::IDENTITY, |m, (c, &v)| m * axis_matrix(c.axis(), v));
                let w = match j.parent {
                    None => (j.offset, local),
                    Some(p) => (world[p].0 + world[p].1 * j.offset, world[p].1 * local),
                };
                world.push(w);
            }
            for (i, j) in bvh.skeleton.joints().iter().enumerate() {
                let tol = 1e-9 * (1.0 + world[i].0.length());
                prop_assert!(pose.positions[i].distance(world[i].0) < tol, "entry {i}: {:?} vs {:?}", pose.positions[i], world[i].0);
                if let Some(p) = j.parent {
                    let bone = pose.positions[i].distance(pose.positions[p]);
                    prop_assert!((bone - j.offset.length()).abs() < 1e-9 * (1.0 + bone));
                }
            }
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let _ = parse(&bytes, "random", ParseOptions::default());
    }

    #[test]
    fn mutated_real_file_never_panics(edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8)) {
        let mut bytes = include_bytes!("../../fixtures/bvh/141_02.bvh")[..6000].to_vec();
        for (at, byte, op) in edits {
            let i = at.index(bytes.len().max(1));
            match op {
                0 if !bytes.is_empty() => { bytes[i] = byte; }
                1 => bytes.insert(i.min(bytes.len()), byte),
                _ if !bytes.is_empty() => { bytes.remove(i); }
                _ => {}
            }
        }
        let _ = parse(&bytes, "mutated", ParseOptions::default());
    }
}

#[test]
fn every_truncation_of_a_real_file_is_ok_or_a_located_error() {
    let bytes = include_bytes!("../../fixtures/bvh/141_02.bvh");
    for end in (0..bytes.len()).step_by(89) {
        match parse(&bytes[..end], "cut.bvh", ParseOptions::default()) {
            Ok(b) => panic!("a cut at byte {end} parsed with {} frames", b.motion.frame_count()),
            Err(e) => assert!(e.line >= 1 && e.column >= 1),
        }
    }
}
