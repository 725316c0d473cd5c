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
    /// How position channel values combine with the joints' OFFSETs.
    #[arg(long, value_enum, default_value_t = PositionChannelsArg::Auto)]
    pub position_channels: PositionChannelsArg,
    /// Keep or drop frame 0 when it is a T-pose added by the BVH conversion (CMU's is).
    #[arg(long, value_enum, default_value_t = TPoseArg::Auto)]
    pub tpose: TPoseArg,
    /// Accept a `Frames:` header that disagrees with the data, keeping the frames present.
    #[arg(long)]
    pub frames_from_data: bool,
}

impl CaptureArgs {
    /// The validated options these flags stand for.
    pub fn options(&self) -> CaptureOptions {
        CaptureOptions {
            position_channels: match self.position_channels {
                PositionChannelsArg::Auto => PositionChannels::Auto,
                PositionChannelsArg::Replace => PositionChannels::Replace,
                PositionChannelsArg::Add => PositionChannels::Add,
            },
            tpose: match self.tpose {
                TPoseArg::Auto => TPosePolicy::Auto,
                TPoseArg::Keep => TPosePolicy::Keep,
                TPoseArg::Drop => TPosePolicy::Drop,
            },
            frame_count: if self.frames_from_data { FrameCount::FromData } else { FrameCount::Strict },
        }
    }

    /// Reads and parses the capture.
    pub fn load(&self) -> Result<Capture, CliError> {
        Ok(Capture::load(&self.file, self.options())?)
    }
}
