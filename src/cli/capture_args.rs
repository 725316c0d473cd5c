//! Flags shared by every command that reads a capture, and their conversion to the library's
//! [`CaptureSource`].

use mocapsim::bvh::{Capture, CaptureOptions, FrameCount, PositionChannels, TPosePolicy};
use mocapsim::sim::CaptureSource;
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

impl From<PositionChannelsArg> for PositionChannels {
    fn from(p: PositionChannelsArg) -> Self {
        match p {
            PositionChannelsArg::Auto => PositionChannels::Auto,
            PositionChannelsArg::Replace => PositionChannels::Replace,
            PositionChannelsArg::Add => PositionChannels::Add,
        }
    }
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

impl From<TPoseArg> for TPosePolicy {
    fn from(t: TPoseArg) -> Self {
        match t {
            TPoseArg::Auto => TPosePolicy::Auto,
            TPoseArg::Keep => TPosePolicy::Keep,
            TPoseArg::Drop => TPosePolicy::Drop,
        }
    }
}

impl CaptureArgs {
    /// The file with the reading options these flags set; the rest follow the run's
    /// configuration.
    pub fn source(&self) -> CaptureSource {
        CaptureSource {
            path: self.file.clone(),
            position_channels: self.position_channels.map(Into::into),
            tpose: self.tpose.map(Into::into),
            frame_count: if self.frames_from_data { FrameCount::FromData } else { FrameCount::Strict },
        }
    }

    /// Reads and parses the capture with these flags over the defaults (for the commands that
    /// run nothing).
    pub fn load(&self) -> Result<Capture, CliError> {
        Ok(Capture::load(&self.file, self.source().options_over(CaptureOptions::default()))?)
    }
}
