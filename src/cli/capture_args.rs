//! Flags shared by every command that reads a capture, and their conversion to
//! [`CaptureOptions`].

use mocapsim::bvh::{Capture, CaptureOptions, FrameCount, PositionChannels, TPosePolicy};
use std::path::PathBuf;

use super::CliError;

/// How position channels combine with OFFSETs (see `mocapsim info`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PositionChannelsArg {
    /// Per joint: replace when the values stay near the OFFSET, add when they stay near zero.
    Auto,
    /// The values replace the OFFSET (Blender's importer).
    Replace,
    /// The values are added to the OFFSET (three.js's loader).
    Add,
}

/// What to do with a leading T-pose frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TPoseArg {
    /// Drop frame 0 when it is detected as an added T-pose.
    Auto,
    /// Keep frame 0.
    Keep,
    /// Drop frame 0.
    Drop,
}

/// The capture file and how to read it.
#[derive(Debug, Clone, clap::Args)]
pub struct CaptureArgs {
    /// The BVH file.
    pub file: PathBuf,
    /// How position channel values combine with the joints' OFFSETs [default: auto].
    #[arg(long, value_enum)]
    pub position_channels: Option<PositionChannelsArg>,
    /// Keep or drop frame 0 when it is a T-pose added by the BVH conversion (CMU's is)
    /// [default: auto].
    #[arg(long, value_enum)]
    pub tpose: Option<TPoseArg>,
    /// Accept a `Frames:` header that disagrees with the data, keeping the frames present.
    #[arg(long)]
    pub frames_from_data: bool,
}

impl CaptureArgs {
    /// The position-channel rule given on the command line, if any.
    pub fn position_channels(&self) -> Option<PositionChannels> {
        self.position_channels.map(|p| match p {
            PositionChannelsArg::Auto => PositionChannels::Auto,
            PositionChannelsArg::Replace => PositionChannels::Replace,
            PositionChannelsArg::Add => PositionChannels::Add,
        })
    }

    /// The T-pose policy given on the command line, if any.
    pub fn tpose(&self) -> Option<TPosePolicy> {
        self.tpose.map(|t| match t {
            TPoseArg::Auto => TPosePolicy::Auto,
            TPoseArg::Keep => TPosePolicy::Keep,
            TPoseArg::Drop => TPosePolicy::Drop,
        })
    }

    /// The validated options these flags stand for, over `base` for what they leave unset.
    pub fn options_over(&self, base: CaptureOptions) -> CaptureOptions {
        CaptureOptions {
            position_channels: self.position_channels().unwrap_or(base.position_channels),
            tpose: self.tpose().unwrap_or(base.tpose),
            frame_count: if self.frames_from_data { FrameCount::FromData } else { FrameCount::Strict },
        }
    }

    /// Reads and parses the capture with these flags over the defaults.
    pub fn load(&self) -> Result<Capture, CliError> {
        self.load_with(CaptureOptions::default())
    }

    /// Reads and parses the capture with these flags over `base`.
    pub fn load_with(&self, base: CaptureOptions) -> Result<Capture, CliError> {
        Ok(Capture::load(&self.file, self.options_over(base))?)
    }
}
