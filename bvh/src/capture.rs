//! A capture ready for use: the parsed file, how its position channels are read, and which of
//! its frames are motion (a detected T-pose frame 0 is left out by default).
//!
//! Frames are always numbered as in the file, from 0: with CMU's T-pose dropped, the motion
//! runs from frame 1.

use crate::Bvh;
use crate::analysis::{TPoseCheck, UnitGuess, UpAxis, detect_tpose, guess_units, guess_up_axis};
use crate::error::BvhError;
use crate::fk::{Kinematics, PositionChannels};
use crate::parse::{FrameCount, ParseOptions};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::Path;

/// What to do with a leading T-pose frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TPosePolicy {
    /// Drop frame 0 when it is detected as an added T-pose (the default).
    #[default]
    Auto,
    /// Always keep frame 0.
    Keep,
    /// Always drop frame 0.
    Drop,
}

/// How to read a capture.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CaptureOptions {
    /// How position channels combine with OFFSETs.
    pub position_channels: PositionChannels,
    /// Whether to drop a leading T-pose frame.
    pub tpose: TPosePolicy,
    /// Accept a `Frames:` count that disagrees with the data.
    #[serde(skip)]
    pub frame_count: FrameCount,
}

/// A parsed capture with its T-pose check and the frames that hold motion.
///
/// ```
/// use mocapsim_bvh::{Capture, CaptureOptions};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
/// let capture = Capture::load(path, CaptureOptions::default()).unwrap();
/// assert!(capture.tpose.detected);
/// assert_eq!(capture.frames(), 1..113); // frame 0 is CMU's T-pose
/// ```
#[derive(Debug, Clone)]
pub struct Capture {
    /// The whole file as parsed.
    pub bvh: Bvh,
    /// The options it was read with.
    pub options: CaptureOptions,
    /// The T-pose check on frame 0.
    pub tpose: TPoseCheck,
    /// The file frame number of the first motion frame (1 when a T-pose is dropped, else 0).
    pub first_frame: usize,
}

impl Capture {
    /// Reads and parses `path`, then checks for a T-pose frame.
    pub fn load(path: impl AsRef<Path>, options: CaptureOptions) -> Result<Capture, BvhError> {
        let bvh = Bvh::from_path_with(path, ParseOptions { frame_count: options.frame_count })?;
        Ok(Capture::from_bvh(bvh, options))
    }

    /// Wraps an already parsed file.
    pub fn from_bvh(bvh: Bvh, options: CaptureOptions) -> Capture {
        let tpose = detect_tpose(&Kinematics::new(&bvh, options.position_channels));
        let drop = match options.tpose {
            TPosePolicy::Auto => tpose.detected,
            TPosePolicy::Keep => false,
            TPosePolicy::Drop => true,
        };
        let first_frame = usize::from(drop && bvh.motion.frame_count() > 0);
        Capture { bvh, options, tpose, first_frame }
    }

    /// Forward kinematics with the capture's position-channel rule.
    pub fn kinematics(&self) -> Kinematics<'_> {
        Kinematics::new(&self.bvh, self.options.position_channels)
    }

    /// File frame numbers of the motion frames.
    pub fn frames(&self) -> Range<usize> {
        self.first_frame..self.bvh.motion.frame_count()
    }

    /// True when frame 0 is left out as a T-pose.
    pub fn tpose_dropped(&self) -> bool {
        self.first_frame == 1
    }

    /// Seconds since the file's frame 0 at file frame `frame`.
    pub fn time_of(&self, frame: usize) -> f64 {
        frame as f64 * self.bvh.motion.frame_time()
    }

    /// The guessed up axis (from the motion frames).
    pub fn guess_up_axis(&self) -> UpAxis {
        guess_up_axis(&self.kinematics())
    }

    /// The guessed length unit along `up`.
    pub fn guess_units(&self, up: UpAxis) -> UnitGuess {
        guess_units(&self.kinematics(), up)
    }
}
