//! glTF 2.0 export of BVH motion captures: a node per skeleton entry with its rest translation,
//! one animation (the roots' translation and every joint's rotation, LINEAR, a key per frame),
//! and a capsule per bone, in metres with +Y up.
//!
//! ```
//! use mocapsim_bvh::{Bvh, Kinematics, PositionChannels, UpAxis};
//! use mocapsim_gltf::{gltf_from_bvh, GltfOptions};
//!
//! let text = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\
//!             \tEnd Site\n\t{\n\t\tOFFSET 0 0 10\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0083333\n\
//!             0 0 0 0 0 0\n1 0 0 90 0 0\n";
//! let bvh = Bvh::parse(text.as_bytes(), "inline.bvh")?;
//! let kin = Kinematics::new(&bvh, PositionChannels::Auto);
//! let opts = GltfOptions { metres_per_unit: 0.01, up: UpAxis::Z, ..GltfOptions::default() };
//! let doc = gltf_from_bvh(&kin, &opts)?;
//! assert_eq!(doc.json().nodes.len(), 2); // Hips and its End Site
//! let glb = doc.to_glb();
//! assert_eq!(&glb[..4], b"glTF");
//! assert!(doc.to_gltf_json().contains("data:application/octet-stream;base64,"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod animation;
mod axes;
mod buffer;
mod document;
mod glb;
mod mesh;

pub use axes::AxisConversion;
pub use document::GltfDocument;
pub use glb::{CHUNK_BIN, CHUNK_JSON, GLB_MAGIC};
/// The glTF JSON types the document is built from (re-exported for [`GltfDocument::json`]).
pub use gltf_json;

use mocapsim_bvh::{Bvh, Capture, Kinematics, UpAxis};
use std::ops::Range;

/// How to export a capture.
#[derive(Debug, Clone, PartialEq)]
pub struct GltfOptions {
    /// Metres per capture unit (CMU files: 0.056444).
    pub metres_per_unit: f64,
    /// The capture's up axis; it becomes glTF's +Y.
    pub up: UpAxis,
    /// Radius of each bone's capsule, in metres.
    pub body_radius_m: f32,
    /// The file frames to export (`None`: all); the first of them is at time 0.
    pub frames: Option<Range<usize>>,
}

impl Default for GltfOptions {
    /// Metres, +Y up, 3 cm capsules, every frame.
    fn default() -> Self {
        GltfOptions { metres_per_unit: 1.0, up: UpAxis::Y, body_radius_m: 0.03, frames: None }
    }
}

impl GltfOptions {
    /// Options for a loaded capture: its guessed up axis and unit, and its motion frames (a
    /// detected T-pose frame left out).
    pub fn for_capture(capture: &Capture) -> Self {
        let up = capture.guess_up_axis();
        let metres_per_unit = capture.guess_units(up).metres_per_unit;
        GltfOptions { metres_per_unit, up, frames: Some(capture.frames()), ..GltfOptions::default() }
    }

    /// The frame range to export, checked against the capture.
    fn checked_frames(&self, bvh: &Bvh) -> Result<Range<usize>, GltfError> {
        if !(self.metres_per_unit.is_finite() && self.metres_per_unit > 0.0) {
            return Err(GltfError::Scale(self.metres_per_unit));
        }
        if !(self.body_radius_m.is_finite() && self.body_radius_m > 0.0) {
            return Err(GltfError::Radius(self.body_radius_m));
        }
        let frame_time = bvh.motion.frame_time();
        if !(frame_time.is_finite() && frame_time > 0.0) {
            return Err(GltfError::FrameTime(frame_time));
        }
        let count = bvh.motion.frame_count();
        let frames = self.frames.clone().unwrap_or(0..count);
        if frames.is_empty() || frames.end > count {
            return Err(GltfError::Frames { frames, count });
        }
        if bvh.skeleton.is_empty() {
            return Err(GltfError::NoJoints);
        }
        Ok(frames)
    }
}

/// Why a capture could not be exported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GltfError {
    /// The frame range is empty or runs past the capture's frames.
    #[error("frames {frames:?} are not a non-empty range within the capture's {count} frames")]
    Frames {
        /// The requested range.
        frames: Range<usize>,
        /// Frames in the capture.
        count: usize,
    },
    /// `metres_per_unit` is not a positive number.
    #[error("metres per unit must be positive, not {0}")]
    Scale(f64),
    /// `body_radius_m` is not a positive number.
    #[error("capsule radius must be positive, not {0} m")]
    Radius(f32),
    /// The capture's frame time is not a positive number.
    #[error("frame time must be positive, not {0} s")]
    FrameTime(f64),
    /// The hierarchy is empty.
    #[error("the capture has no joints")]
    NoJoints,
    /// A joint's transform is not finite at some frame.
    #[error("joint {joint} has a non-finite transform at frame {frame}")]
    NonFinite {
        /// The joint's display name.
        joint: String,
        /// The file frame.
        frame: usize,
    },
}

/// Exports a capture, read through `kinematics` (which fixes how position channels combine with
/// OFFSETs), as a glTF document.
///
/// Node `i` is skeleton entry `i` (End Sites included), named by
/// [`mocapsim_bvh::Skeleton::display_name`], with the entry's OFFSET as its translation; the node
/// tree mirrors the hierarchy and the scene holds the roots. The animation has a LINEAR
/// translation track for each root and each joint with position channels, and a rotation track
/// for every ROOT and JOINT, one key per exported frame at `(frame − first) × frame_time`. Each
/// joint with bones gets a mesh with one capsule primitive per bone (bones shorter than 0.1 mm
/// are skipped), drawn in the joint's frame towards the child's translation at the first
/// exported frame. Everything is in metres, +Y up (see [`AxisConversion`]).
pub fn gltf_from_bvh(kinematics: &Kinematics<'_>, opts: &GltfOptions) -> Result<GltfDocument, GltfError> {
    document::build(kinematics, opts)
}
