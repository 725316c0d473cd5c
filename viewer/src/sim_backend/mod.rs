//! The real backend: the viewer driving mocapsim's simulator on a BVH capture.
//!
//! The capture is read and prepared (forward kinematics of every frame) once and kept; each
//! simulation runs [`mocapsim_sim::run`] with the trace (errors and forces) and the body poses
//! recorded and is converted to a [`Playback`] in the viewer's Y-up metre space
//! ([`RenderSpace`]), forces included. The last run
//! is kept too, so exporting its metrics or motion (BVH, by [`simulated_bvh`]) does not
//! simulate it again.

mod convert;
mod space;

use std::path::Path;
use std::sync::{Arc, Mutex};

use mocapsim_bvh::write_bvh;
use mocapsim_output::{Overwrite, write_bytes, write_file};
use mocapsim_sim::export::simulated_bvh;
pub use mocapsim_sim::{CaptureSource, LoadedCapture, SimulatedRun};
use mocapsim_sim::{MetricsDoc, Record, RunOutput, Scenario, SimConfig};

use crate::backend::{Backend, CaptureInfo};
use crate::playback::Playback;
pub use convert::{body_shape, body_shapes, playback_from_run, run_forces};
pub use space::RenderSpace;

/// What the run records: the per-joint errors and body poses the viewer draws, and (with the
/// trace) the per-frame forces of the force arrows and plot.
pub const RECORD: Record = Record { trace: true, poses: true, momenta: false };

/// The viewer's backend on the real simulator.
pub struct SimBackend {
    source: CaptureSource,
    loaded: Mutex<Arc<LoadedCapture>>,
    last: Mutex<Option<Arc<SimulatedRun>>>,
}

impl SimBackend {
    /// Reads and prepares the capture with the options `config` implies.
    pub fn load(source: CaptureSource, config: &SimConfig) -> Result<SimBackend, String> {
        let loaded = source.load(config).map_err(|e| e.to_string())?;
        Ok(SimBackend { source, loaded: Mutex::new(Arc::new(loaded)), last: Mutex::new(None) })
    }

    /// The capture file.
    pub fn path(&self) -> &Path {
        &self.source.path
    }

    /// The capture as read last (the one runs under the initial configuration use).
    pub fn current(&self) -> Result<Arc<LoadedCapture>, String> {
        self.loaded.lock().map(|l| Arc::clone(&l)).map_err(|_| poisoned())
    }

    /// The capture read as `config` needs it: the kept one, unless the configuration changes
    /// how the file is read (then it is read again and kept instead).
    pub fn capture_for(&self, config: &SimConfig) -> Result<Arc<LoadedCapture>, String> {
        let options = self.source.options(config);
        let mut loaded = self.loaded.lock().map_err(|_| poisoned())?;
        if loaded.options != options {
            *loaded = Arc::new(self.source.load_with(options).map_err(|e| e.to_string())?);
        }
        Ok(Arc::clone(&loaded))
    }

    /// Simulates under `config`, or returns the last run if it had the same configuration.
    pub fn simulated(&self, config: &SimConfig) -> Result<Arc<SimulatedRun>, String> {
        self.simulated_with_progress(config, &|_| {})
    }

    /// [`Self::simulated`], reporting the fraction of frames simulated to `progress`.
    pub fn simulated_with_progress(&self, config: &SimConfig, progress: &dyn Fn(f32)) -> Result<Arc<SimulatedRun>, String> {
        if let Some(last) = self.last.lock().map_err(|_| poisoned())?.as_ref()
            && last.config == *config
        {
            return Ok(Arc::clone(last));
        }
        let loaded = self.capture_for(config)?;
        let simulated = Arc::new(loaded.simulate(config, RECORD, progress).map_err(|e| e.to_string())?);
        *self.last.lock().map_err(|_| poisoned())? = Some(Arc::clone(&simulated));
        Ok(simulated)
    }

    /// The playback of a run under `config`.
    pub fn playback(&self, config: &SimConfig) -> Result<Playback, String> {
        self.playback_with_progress(config, &|_| {})
    }

    /// [`Self::playback`], reporting the simulation's progress.
    fn playback_with_progress(&self, config: &SimConfig, progress: &dyn Fn(f32)) -> Result<Playback, String> {
        let simulated = self.simulated_with_progress(config, progress)?;
        let space = render_space(&simulated.output)?;
        playback_from_run(&simulated.loaded.prepared, &simulated.output, &space)
    }

    /// Output files must never replace the capture.
    fn inputs(&self) -> [&Path; 1] {
        [self.source.path.as_path()]
    }
}

/// The render space of a run: its up axis and metres per unit.
pub fn render_space(out: &RunOutput) -> Result<RenderSpace, String> {
    let metres = if out.info.metres_per_unit.is_finite() && out.info.metres_per_unit > 0.0 { out.info.metres_per_unit } else { out.info.unit_scale };
    RenderSpace::new(out.info.up, metres)
}

fn poisoned() -> String {
    "an earlier simulation thread crashed; restart the viewer".to_string()
}

impl Backend for SimBackend {
    fn capture_info(&self) -> CaptureInfo {
        let name = self.source.path.file_name().map_or_else(|| self.source.path.display().to_string(), |n| n.to_string_lossy().into_owned());
        let (joint_names, frame_time) = match self.current() {
            Ok(l) => (l.prepared.names.clone(), l.prepared.frame_time),
            Err(_) => (Vec::new(), 0.0),
        };
        CaptureInfo { name, source: Some(self.source.path.clone()), joint_names, frame_time }
    }

    fn simulate(&self, s: &SimConfig, progress: &dyn Fn(f32)) -> Result<Playback, String> {
        let playback = self.playback_with_progress(s, progress)?;
        progress(1.0);
        Ok(playback)
    }

    fn export_bvh(&self, s: &SimConfig, path: &Path) -> Result<(), String> {
        let simulated = self.simulated(s)?;
        let loaded = &simulated.loaded;
        let bvh = simulated_bvh(&loaded.capture, &loaded.prepared, &simulated.output).map_err(|e| e.to_string())?;
        write_file(path, Overwrite::Allow, &self.inputs(), |w| write_bvh(&bvh, w)).map_err(|e| e.to_string())
    }

    fn metrics_json(&self, s: &SimConfig) -> Result<String, String> {
        let simulated = self.simulated(s)?;
        let doc = MetricsDoc::new(&simulated.output, self.source.path.display().to_string());
        doc.to_json_pretty().map(|text| text + "\n").map_err(|e| e.to_string())
    }

    fn load_scenario(&self, path: &Path) -> Result<SimConfig, String> {
        Scenario::load(path).map(|s| s.config).map_err(|e| e.to_string())
    }

    fn save_scenario(&self, s: &SimConfig, path: &Path) -> Result<(), String> {
        let toml = Scenario { path: path.to_path_buf(), config: s.clone() }.to_toml();
        write_bytes(path, Overwrite::Allow, &self.inputs(), toml.as_bytes()).map_err(|e| e.to_string())
    }
}
