//! BVH motion captures for mocapsim: a located-error parser, forward kinematics, a lossless
//! writer, and the checks a capture needs before simulation (T-pose frame, up axis, units).
//!
//! ```
//! use mocapsim_bvh::{Bvh, Kinematics, PositionChannels};
//!
//! let text = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\
//!             \tEnd Site\n\t{\n\t\tOFFSET 0 10 0\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0083333\n\
//!             0 0 0 0 0 0\n1 0 0 90 0 0\n";
//! let bvh = Bvh::parse(text.as_bytes(), "inline.bvh")?;
//! let kin = Kinematics::new(&bvh, PositionChannels::Auto);
//! let tip = kin.pose(1).positions[1];
//! assert!((tip - glam::DVec3::new(-9.0, 0.0, 0.0)).length() < 1e-9);
//! # Ok::<(), mocapsim_bvh::ParseError>(())
//! ```

mod analysis;
mod capture;
mod channel;
mod error;
mod fk;
mod frames;
mod lexer;
mod motion;
mod parse;
mod skeleton;
mod write;

pub use analysis::{TPOSE_WINDOW, TPoseCheck, UnitGuess, UpAxis, detect_tpose, guess_units, guess_up_axis, sample_poses, units_from, up_axis_from};
pub use capture::{Capture, CaptureOptions, TPosePolicy};
pub use channel::{Axis, Channel, UnknownChannel};
pub use error::{BvhError, ParseError};
pub use fk::{Kinematics, Pose, PositionChannels, channel_rotation};
pub use lexer::{Lexer, Token};
pub use motion::Motion;
pub use parse::{FrameCount, MAX_CHANNELS_PER_JOINT, MAX_DEPTH, ParseOptions, parse};
pub use skeleton::{Joint, JointKind, Skeleton};
pub use write::write_bvh;

use serde::{Deserialize, Serialize};
use std::path::Path;

/// A parsed BVH file: the hierarchy and its motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bvh {
    /// Joints and End Sites.
    pub skeleton: Skeleton,
    /// Frame time and channel values.
    pub motion: Motion,
}

impl Bvh {
    /// Parses BVH text with default options; `source_name` appears in error messages.
    pub fn parse(text: &[u8], source_name: &str) -> Result<Bvh, ParseError> {
        parse(text, source_name, ParseOptions::default())
    }

    /// Reads and parses a file.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Bvh, BvhError> {
        Self::from_path_with(path, ParseOptions::default())
    }

    /// Reads and parses a file with the given options.
    pub fn from_path_with(path: impl AsRef<Path>, options: ParseOptions) -> Result<Bvh, BvhError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| BvhError::Io { path: path.to_path_buf(), source })?;
        Ok(parse(&bytes, &path.display().to_string(), options)?)
    }

    /// The file as BVH text (see [`write_bvh`]).
    pub fn to_bvh_string(&self) -> String {
        let mut out = Vec::new();
        write_bvh(self, &mut out).expect("writing to memory cannot fail");
        String::from_utf8(out).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
    }

    /// This capture without its first `n` frames (for dropping a T-pose frame).
    pub fn without_leading_frames(&self, n: usize) -> Bvh {
        let mut out = self.clone();
        out.motion.retain_frames(n..self.motion.frame_count());
        out
    }
}
