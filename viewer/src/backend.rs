//! The interface the viewer uses to run simulations and read/write files.
//!
//! The real implementation lives with the simulator; the viewer only calls it,
//! always from a background thread.

use std::path::Path;

use crate::playback::Playback;
use crate::settings::Settings;

/// What the viewer needs from the simulator. All methods may block; the viewer
/// calls them off the UI thread.
pub trait Backend: Send + Sync + 'static {
    /// Runs a whole simulation, calling `progress` with values in `0.0..=1.0`.
    fn simulate(&self, s: &Settings, progress: &dyn Fn(f32)) -> Result<Playback, String>;
    /// Writes the simulated motion as a BVH file.
    fn export_bvh(&self, s: &Settings, path: &Path) -> Result<(), String>;
    /// Returns the run's metrics as a JSON document.
    fn metrics_json(&self, s: &Settings) -> Result<String, String>;
    /// Reads settings from a scenario file.
    fn load_scenario(&self, path: &Path) -> Result<Settings, String>;
    /// Writes settings to a scenario file.
    fn save_scenario(&self, s: &Settings, path: &Path) -> Result<(), String>;
}
