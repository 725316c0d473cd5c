//! Playing a glTF animation back as a reader does: each node's rest transform, overridden by
//! its sampled translation and rotation tracks (LINEAR), composed from the scene's roots. Shared
//! by the glTF crate's round-trip tests and the CLI's `simulate --out x.glb` test.

#![allow(dead_code)]

use glam::{DQuat, DVec3, Quat, Vec3};
use gltf::animation::util::ReadOutputs;

/// A node's transform as a reader sees it: rest values, overridden by sampled tracks.
#[derive(Default)]
pub struct Tracks {
    /// Key times and local translations.
    pub translation: Option<(Vec<f32>, Vec<Vec3>)>,
    /// Key times and local rotations.
    pub rotation: Option<(Vec<f32>, Vec<Quat>)>,
}

/// The key interval holding `t` and the fraction of the way through it (LINEAR sampling).
pub fn locate(times: &[f32], t: f32) -> (usize, usize, f64) {
    let k = times.partition_point(|&x| x <= t).clamp(1, times.len()) - 1;
    if k + 1 == times.len() {
        return (k, k, 0.0);
    }
    let u = f64::from(t - times[k]) / f64::from(times[k + 1] - times[k]);
    (k, k + 1, u.clamp(0.0, 1.0))
}

/// World positions of every node at time `t`, by composing local transforms from the roots.
pub fn world_positions(doc: &gltf::Document, tracks: &[Tracks], t: f32) -> Vec<DVec3> {
    let mut out = vec![DVec3::NAN; doc.nodes().len()];
    let mut stack: Vec<(gltf::Node, DVec3, DQuat)> = doc.default_scene().unwrap().nodes().map(|n| (n, DVec3::ZERO, DQuat::IDENTITY)).collect();
    while let Some((node, parent_p, parent_q)) = stack.pop() {
        let (rest_t, rest_r, scale) = node.transform().decomposed();
        assert_eq!(scale, [1.0; 3], "no node is scaled");
        let tr = &tracks[node.index()];
        let local_t = match &tr.translation {
            Some((times, values)) => {
                let (a, b, u) = locate(times, t);
                values[a].as_dvec3().lerp(values[b].as_dvec3(), u)
            }
            None => Vec3::from(rest_t).as_dvec3(),
        };
        let local_r = match &tr.rotation {
            Some((times, values)) => {
                let (a, b, u) = locate(times, t);
                values[a].as_dquat().slerp(values[b].as_dquat(), u)
            }
            None => Quat::from_array(rest_r).as_dquat(),
        };
        let p = parent_p + parent_q * local_t;
        let q = parent_q * local_r;
        out[node.index()] = p;
        stack.extend(node.children().map(|c| (c, p, q)));
    }
    out
}

/// Every node's tracks from the document's first animation, read from `blob` (the GLB's BIN
/// chunk); panics on any track but translation or rotation.
pub fn read_tracks(doc: &gltf::Document, blob: &[u8]) -> Vec<Tracks> {
    let mut tracks: Vec<Tracks> = (0..doc.nodes().len()).map(|_| Tracks::default()).collect();
    let animation = doc.animations().next().expect("one animation");
    for channel in animation.channels() {
        let reader = channel.reader(|_| Some(blob));
        let times: Vec<f32> = reader.read_inputs().unwrap().collect();
        let node = channel.target().node().index();
        match reader.read_outputs().unwrap() {
            ReadOutputs::Translations(v) => tracks[node].translation = Some((times, v.map(Vec3::from).collect())),
            ReadOutputs::Rotations(v) => tracks[node].rotation = Some((times, v.into_f32().map(Quat::from_array).collect())),
            _ => panic!("only translation and rotation tracks are expected"),
        }
    }
    tracks
}
