//! The animation: every joint's local transform at every exported frame, in glTF axes.

use crate::GltfError;
use crate::axes::AxisConversion;
use crate::buffer::Builder;
use gltf_json::animation::{Channel, Interpolation, Property, Sampler, Target};
use gltf_json::validation::Checked;
use gltf_json::{Animation, Index};
use mocapsim_bvh::Kinematics;
use std::ops::Range;

/// Keyframes of one capture: a time per frame and, per skeleton entry, the tracks it animates.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Tracks {
    /// Seconds from the first exported frame.
    pub times: Vec<f32>,
    /// Local translation per frame for the roots and for joints with position channels.
    pub translations: Vec<Option<Vec<[f32; 3]>>>,
    /// Local rotation (x, y, z, w) per frame for every ROOT and JOINT; `None` for End Sites.
    pub rotations: Vec<Option<Vec<[f32; 4]>>>,
}

/// Samples the local transforms of `frames` through the bvh crate's forward kinematics, so
/// its rule for position channels (replace or add to the OFFSET) is the one exported.
pub(crate) fn sample(kin: &Kinematics<'_>, conv: &AxisConversion, frames: Range<usize>) -> Result<Tracks, GltfError> {
    let bvh = kin.bvh();
    let skeleton = &bvh.skeleton;
    let frame_time = bvh.motion.frame_time();
    let mut tracks = Tracks { times: (0..frames.len()).map(|k| (k as f64 * frame_time) as f32).collect(), ..Tracks::default() };
    for (i, joint) in skeleton.joints().iter().enumerate() {
        let moves = joint.parent.is_none() || kin.position_rule(i).is_some();
        tracks.translations.push(moves.then(Vec::new));
        tracks.rotations.push((!joint.is_end_site()).then(Vec::new));
    }
    for frame in frames {
        let row = bvh.motion.frame(frame);
        for i in 0..skeleton.len() {
            let (t, r) = kin.local_transform(i, row);
            let (t, r) = (conv.point(t), conv.rotation(r));
            if !(t.is_finite() && r.is_finite()) {
                return Err(GltfError::NonFinite { joint: skeleton.display_name(i), frame });
            }
            if let Some(track) = &mut tracks.translations[i] {
                track.push(t.as_vec3().to_array());
            }
            if let Some(track) = &mut tracks.rotations[i] {
                // Keep neighbouring keys in one hemisphere so interpolation takes the short way.
                let previous = track.last().map(|&q| glam::Quat::from_array(q).as_dquat());
                let r = if previous.is_some_and(|p| p.dot(r) < 0.0) { -r } else { r };
                track.push(r.as_quat().normalize().to_array());
            }
        }
    }
    Ok(tracks)
}

/// Writes the tracks as one animation with LINEAR samplers sharing one time accessor; node `i`
/// is skeleton entry `i`.
pub(crate) fn write(builder: &mut Builder, tracks: &Tracks) -> Animation {
    let times: Vec<[f32; 1]> = tracks.times.iter().map(|&t| [t]).collect();
    let input = builder.floats(&times, None, true);
    let mut animation =
        Animation { extensions: None, extras: Default::default(), channels: Vec::new(), name: Some("motion".into()), samplers: Vec::new() };
    let mut add = |node: usize, output, path| {
        let sampler = Index::push(
            &mut animation.samplers,
            Sampler { extensions: None, extras: Default::default(), input, interpolation: Checked::Valid(Interpolation::Linear), output },
        );
        let target = Target { extensions: None, extras: Default::default(), node: Index::new(node as u32), path: Checked::Valid(path) };
        animation.channels.push(Channel { sampler, target, extensions: None, extras: Default::default() });
    };
    for (node, track) in tracks.translations.iter().enumerate() {
        if let Some(track) = track {
            add(node, builder.floats(track, None, false), Property::Translation);
        }
    }
    for (node, track) in tracks.rotations.iter().enumerate() {
        if let Some(track) = track {
            add(node, builder.floats(track, None, false), Property::Rotation);
        }
    }
    animation
}
