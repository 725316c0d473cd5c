//! `tuned.json`: the tuner's result, read back by `simulate --params` and scenario files.
//!
//! The type lives here, not in `mocapsim-tune` which fills and writes it, because sim reads it
//! (a scenario's `params` key) and tune depends on sim; `mocapsim_tune` re-exports it. Reading
//! needs only `kf`, `kvc` and `order`: everything else takes a default when absent, so a
//! hand-written file works.

use crate::config::{BodyModel, ControllerKind, SimConfig};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A `tuned.json`: the parameters found and what they were tuned for, then how the search went.
/// The fields are in the file's order (`kf`, `kvc`, `order`, `mean_sq_err`, `evaluations` first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedParams {
    /// Velocity gain.
    pub kf: f64,
    /// Velocity scale.
    pub kvc: f64,
    /// Central-difference points.
    pub order: usize,
    /// ē²ρ of the best candidate, the mean over the files.
    #[serde(default)]
    pub mean_sq_err: Option<f64>,
    /// Candidates simulated, over every method.
    #[serde(default)]
    pub evaluations: usize,
    /// Position gain: the base configuration's, else `Kf²/4` for the laws that use one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<f64>,
    /// σ²ρ of the best candidate.
    #[serde(default)]
    pub var: f64,
    /// The controller the parameters were tuned for.
    #[serde(default)]
    pub controller: Option<ControllerKind>,
    /// The body model they were tuned for.
    #[serde(default)]
    pub model: Option<BodyModel>,
    /// The captures tuned on, as given.
    #[serde(default)]
    pub files: Vec<String>,
    /// The best candidate's ē²ρ on each capture.
    #[serde(default)]
    pub per_file_mean_sq_err: Vec<f64>,
    /// Candidates that diverged, fell or were invalid, over every method (with pruning, those
    /// that did so before they were pruned).
    #[serde(default)]
    pub failed: usize,
    /// Candidates whose simulation stopped early because they could no longer beat an
    /// earlier one (Monte Carlo's pruning), over every method.
    #[serde(default)]
    pub pruned: usize,
    /// Whether the Monte Carlo search pruned (`false` with `--exhaustive`, and in files
    /// written before pruning existed).
    #[serde(default)]
    pub prune: bool,
    /// The search was stopped early (Ctrl-C).
    #[serde(default)]
    pub stopped: bool,
    /// The search's RNG seed.
    #[serde(default)]
    pub seed: u64,
    /// Points per run.
    #[serde(default)]
    pub points: usize,
    /// Largest central-difference order tried.
    #[serde(default)]
    pub max_order: usize,
    /// Chained runs.
    #[serde(default)]
    pub runs: usize,
    /// Half-width of the random step.
    #[serde(default)]
    pub step: f64,
    /// Worker threads.
    #[serde(default)]
    pub threads: usize,
    /// Seconds the whole command took.
    #[serde(default)]
    pub wall_seconds: f64,
    /// Candidates simulated per second of searching.
    #[serde(default)]
    pub simulations_per_second: f64,
    /// One summary per method run, in the order they ran.
    #[serde(default)]
    pub methods: Vec<TunedMethod>,
}

/// One method's search in a `tuned.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedMethod {
    /// The method's name (`monte-carlo`, `nelder-mead`: `mocapsim_tune::Method::name`, which
    /// sim cannot name).
    pub method: String,
    /// Candidates it simulated.
    pub evaluations: usize,
    /// Of those, the ones that failed.
    pub failed: usize,
    /// Of those, the ones stopped early because they could no longer beat an earlier one.
    #[serde(default)]
    pub pruned: usize,
    /// Its best candidate.
    pub best: Option<TunedCandidate>,
    /// The best of each of its runs.
    pub run_bests: Vec<Option<TunedCandidate>>,
    /// It was stopped early.
    pub stopped: bool,
    /// Seconds it took.
    pub wall_seconds: f64,
}

/// A candidate as a `tuned.json` lists it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TunedCandidate {
    /// Velocity gain.
    pub kf: f64,
    /// Velocity scale.
    pub kvc: f64,
    /// Central-difference points.
    pub order: usize,
    /// Its ē²ρ; `None` when it failed.
    pub mean_sq_err: Option<f64>,
}

/// A `tuned.json` could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a tuned-parameters JSON.
    #[error("{}: not a tuned-parameters file (expected JSON with kf, kvc and order): {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The JSON error (with line and column).
        source: serde_json::Error,
    },
}

impl TunedParams {
    /// Reads a `tuned.json`.
    pub fn load(path: &Path) -> Result<TunedParams, ParamsError> {
        let text = std::fs::read_to_string(path).map_err(|source| ParamsError::Io { path: path.to_path_buf(), source })?;
        TunedParams::from_json(&text).map_err(|source| ParamsError::Json { path: path.to_path_buf(), source })
    }

    /// Parses `tuned.json` text.
    pub fn from_json(text: &str) -> Result<TunedParams, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// The file's text: pretty-printed JSON with a final newline.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self).map(|text| text + "\n")
    }

    /// Sets these parameters (and the controller and model they were tuned for) on `config`.
    pub fn apply(&self, config: &mut SimConfig) {
        config.kf = Some(self.kf);
        config.kvc = Some(self.kvc);
        config.order = Some(self.order);
        if let Some(kp) = self.kp {
            config.kp = Some(kp);
        }
        if let Some(c) = self.controller {
            config.controller = c;
        }
        if let Some(m) = self.model {
            config.model = m;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hand_written_file_needs_only_kf_kvc_and_order() {
        let t = TunedParams::from_json(r#"{"kf": 30, "kvc": 1.5, "order": 5, "unknown": [1]}"#).unwrap();
        let mut config = SimConfig::default();
        t.apply(&mut config);
        assert_eq!((config.kf, config.kvc, config.order, config.kp), (Some(30.0), Some(1.5), Some(5), None));
        assert_eq!(config.controller, SimConfig::default().controller);
        let e = TunedParams::from_json(r#"{"kf": 30, "kvc": 1.5}"#).unwrap_err();
        assert!(e.to_string().contains("order"), "{e}");
    }
}
