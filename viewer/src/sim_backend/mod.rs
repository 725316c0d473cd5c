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

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use mocapsim_bvh::{Capture, CaptureOptions, FrameCount, PositionChannels, TPosePolicy, write_bvh};
use mocapsim_output::{Overwrite, write_bytes, write_file};
use mocapsim_sim::export::simulated_bvh;
use mocapsim_sim::{MetricsDoc, PreparedCapture, Record, RunOutput, Scenario, SimConfig, run_with_progress};

use crate::backend::{Backend, CaptureInfo};
use crate::playback::Playback;
pub use convert::{body_shape, playback_from_run, run_forces};
pub use space::RenderSpace;

/// What the run records: the per-joint errors and body poses the viewer draws, and (with the
/// trace) the per-frame forces of the force arrows and plot.
pub const RECORD: Record = Record { trace: true, poses: true, momenta: false };

/// Where the capture comes from and how to read it. Options left `None` follow the
/// configuration (its `position_channels` and `tpose`), as `mocapsim simulate` does.
#[derive(Clone, Debug, PartialEq)]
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
    /// The file read with the configuration's options and no overrides.
    pub fn new(path: impl Into<PathBuf>) -> CaptureSource {
        CaptureSource { path: path.into(), position_channels: None, tpose: None, frame_count: FrameCount::Strict }
    }

    /// The options to read the capture with under `config`.
    pub fn options(&self, config: &SimConfig) -> CaptureOptions {
        CaptureOptions {
            position_channels: self.position_channels.unwrap_or(config.position_channels),
            tpose: self.tpose.unwrap_or(config.tpose),
            frame_count: self.frame_count,
        }
    }
}

/// A capture read with one set of options, prepared for simulation.
pub struct LoadedCapture {
    /// The options it was read with.
    pub options: CaptureOptions,
    /// The parsed file.
    pub capture: Capture,
    /// Its forward kinematics.
    pub prepared: PreparedCapture,
}

impl LoadedCapture {
    fn load(source: &CaptureSource, options: CaptureOptions) -> Result<LoadedCapture, String> {
        let capture = Capture::load(&source.path, options).map_err(|e| e.to_string())?;
        let prepared = PreparedCapture::new(&capture).with_source(source.path.display().to_string());
        Ok(LoadedCapture { options, capture, prepared })
    }
}

/// A finished run and what it ran on.
pub struct Simulated {
    /// The configuration it ran with.
    pub config: SimConfig,
    /// The capture it ran on.
    pub loaded: Arc<LoadedCapture>,
    /// The run.
    pub output: Arc<RunOutput>,
}

/// The viewer's backend on the real simulator.
pub struct SimBackend {
    source: CaptureSource,
    loaded: Mutex<Arc<LoadedCapture>>,
    last: Mutex<Option<Arc<Simulated>>>,
}

impl SimBackend {
    /// Reads and prepares the capture with the options `config` implies.
    pub fn load(source: CaptureSource, config: &SimConfig) -> Result<SimBackend, String> {
        let loaded = LoadedCapture::load(&source, source.options(config))?;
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
            *loaded = Arc::new(LoadedCapture::load(&self.source, options)?);
        }
        Ok(Arc::clone(&loaded))
    }

    /// Simulates under `config`, or returns the last run if it had the same configuration.
    pub fn simulated(&self, config: &SimConfig) -> Result<Arc<Simulated>, String> {
        self.simulated_with_progress(config, &|_| {})
    }

    /// [`Self::simulated`], reporting the fraction of frames simulated to `progress`.
    pub fn simulated_with_progress(&self, config: &SimConfig, progress: &dyn Fn(f32)) -> Result<Arc<Simulated>, String> {
        if let Some(last) = self.last.lock().map_err(|_| poisoned())?.as_ref()
            && last.config == *config
        {
            return Ok(Arc::clone(last));
        }
        let loaded = self.capture_for(config)?;
        let output = run_with_progress(&loaded.prepared, config, RECORD, progress).map_err(|e| e.to_string())?;
        let simulated =
            Arc::new(Simulated { config: config.clone(), loaded, output: Arc::new(output) });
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
    let metres = if out.info.metres_per_unit.is_finite() && out.info.metres_per_unit > 0.0 {
        out.info.metres_per_unit
    } else {
        out.info.unit_scale
    };
    RenderSpace::new(out.info.up, metres)
}

fn poisoned() -> String {
    "an earlier simulation thread crashed; restart the viewer".to_string()
}

impl Backend for SimBackend {
    fn capture_info(&self) -> CaptureInfo {
        let name = self
            .source
            .path
            .file_name()
            .map_or_else(|| self.source.path.display().to_string(), |n| n.to_string_lossy().into_owned());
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
        Scenario::load(path).map_err(|e| e.to_string())
    }

    fn save_scenario(&self, s: &SimConfig, path: &Path) -> Result<(), String> {
        write_bytes(path, Overwrite::Allow, &self.inputs(), Scenario::to_toml(s).as_bytes()).map_err(|e| e.to_string())
    }
}
