//! The one way into a run on a capture file: where the file is and how a caller wants it read
//! ([`CaptureSource`]), the file read and prepared once ([`LoadedCapture`]), and a finished run
//! with what it ran on ([`SimulatedRun`]). Every command and the viewer go through it, so the
//! rule "the caller's reading options over the configuration's" is written once.
//!
//! ```
//! use mocapsim_sim::{CaptureSource, Record, SimConfig};
//! use std::sync::Arc;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
//! let config = SimConfig { frames: Some([1, 20]), ..SimConfig::default() };
//! let loaded = Arc::new(CaptureSource::new(path).load(&config).unwrap());
//! assert_eq!(loaded.prepared.first_frame, 1); // CMU's T-pose frame 0 is dropped
//! let run = loaded.simulate(&config, Record::default(), &|_| {}).unwrap();
//! assert_eq!(run.output.frames, (1..=20).collect::<Vec<_>>());
//! let err = CaptureSource::new("missing.bvh").load(&config).unwrap_err();
//! assert!(err.to_string().contains("missing.bvh"));
//! ```

use crate::config::SimConfig;
use crate::prepared::PreparedCapture;
use crate::run::{Record, RunOutput, run_with_progress};
use crate::setup::ConfigError;
use mocapsim_bvh::{BvhError, Capture, CaptureOptions, FrameCount, PositionChannels, TPosePolicy};
use std::path::PathBuf;
use std::sync::Arc;

/// A capture file and how to read it. The options left `None` follow the run's configuration
/// (its `position_channels` and `tpose`): command-line flags override a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct CaptureSource {
    /// The BVH file.
    pub path: PathBuf,
    /// Position-channel rule that overrides the configuration's.
    pub position_channels: Option<PositionChannels>,
    /// T-pose policy that overrides the configuration's.
    pub tpose: Option<TPosePolicy>,
    /// How to treat a `Frames:` header that disagrees with the data.
    pub frame_count: FrameCount,
}

impl CaptureSource {
    /// The file, read as the configuration says.
    pub fn new(path: impl Into<PathBuf>) -> CaptureSource {
        CaptureSource { path: path.into(), position_channels: None, tpose: None, frame_count: FrameCount::Strict }
    }

    /// The options to read the file with: these over `base`'s.
    pub fn options_over(&self, base: CaptureOptions) -> CaptureOptions {
        CaptureOptions {
            position_channels: self.position_channels.unwrap_or(base.position_channels),
            tpose: self.tpose.unwrap_or(base.tpose),
            frame_count: self.frame_count,
        }
    }

    /// The options to read the file with for a run under `config`.
    pub fn options(&self, config: &SimConfig) -> CaptureOptions {
        let base = CaptureOptions { position_channels: config.position_channels, tpose: config.tpose, ..CaptureOptions::default() };
        self.options_over(base)
    }

    /// Reads and prepares the file for runs under `config`. Errors name the file (and the
    /// line, for a malformed one).
    pub fn load(&self, config: &SimConfig) -> Result<LoadedCapture, BvhError> {
        self.load_with(self.options(config))
    }

    /// Reads and prepares the file with `options`.
    pub fn load_with(&self, options: CaptureOptions) -> Result<LoadedCapture, BvhError> {
        let capture = Capture::load(&self.path, options)?;
        let prepared = PreparedCapture::new(&capture).with_source(self.path.display().to_string());
        Ok(LoadedCapture { options, capture, prepared })
    }
}

/// A capture read with one set of options and prepared for runs (forward kinematics of every
/// frame, computed once).
#[derive(Debug, Clone)]
pub struct LoadedCapture {
    /// The options it was read with.
    pub options: CaptureOptions,
    /// The parsed file (the simulated BVH keeps its hierarchy and frame numbering).
    pub capture: Capture,
    /// Its forward kinematics.
    pub prepared: PreparedCapture,
}

impl LoadedCapture {
    /// Runs `config` on this capture, recording what `record` asks for and reporting the
    /// fraction of frames simulated to `progress`.
    pub fn simulate(self: &Arc<Self>, config: &SimConfig, record: Record, progress: &dyn Fn(f32)) -> Result<SimulatedRun, ConfigError> {
        let output = run_with_progress(&self.prepared, config, record, progress)?;
        Ok(SimulatedRun { config: config.clone(), loaded: Arc::clone(self), output })
    }
}

/// A finished run and what it ran on: what exports (metrics, BVH, glTF, CSV) and the viewer
/// read, without simulating again.
#[derive(Debug, Clone)]
pub struct SimulatedRun {
    /// The configuration it ran with.
    pub config: SimConfig,
    /// The capture it ran on.
    pub loaded: Arc<LoadedCapture>,
    /// The run.
    pub output: RunOutput,
}
