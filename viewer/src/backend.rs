//! The interface the viewer uses to run simulations and read/write files.
//!
//! The real implementation is [`crate::sim_backend::SimBackend`]; tests use a test double.
//! The viewer calls every method but [`Backend::capture_info`] from a background thread.

use std::path::{Path, PathBuf};

use mocapsim_sim::SimConfig;

use crate::playback::Playback;

/// What the viewer needs to know about the capture before any simulation has run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaptureInfo {
    /// Short name for the window title, e.g. the file name.
    pub name: String,
    /// The capture file, which output files must never replace.
    pub source: Option<PathBuf>,
    /// Joint names (index = joint id), as the side panel lists them.
    pub joint_names: Vec<String>,
    /// Seconds per frame (sets the controller defaults shown in the panel).
    pub frame_time: f64,
}

/// What the viewer needs from the simulator. All methods but `capture_info` may block.
pub trait Backend: Send + Sync + 'static {
    /// The capture being simulated.
    fn capture_info(&self) -> CaptureInfo;
    /// Runs a whole simulation, calling `progress` with values in `0.0..=1.0`.
    fn simulate(&self, s: &SimConfig, progress: &dyn Fn(f32)) -> Result<Playback, String>;
    /// Writes the simulated motion as a BVH file.
    fn export_bvh(&self, s: &SimConfig, path: &Path) -> Result<(), String>;
    /// Returns the run's metrics as a JSON document.
    fn metrics_json(&self, s: &SimConfig) -> Result<String, String>;
    /// Reads settings from a scenario file.
    fn load_scenario(&self, path: &Path) -> Result<SimConfig, String>;
    /// Writes settings to a scenario file.
    fn save_scenario(&self, s: &SimConfig, path: &Path) -> Result<(), String>;
}
