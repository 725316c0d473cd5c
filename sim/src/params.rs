//! Controller parameters saved by the tuner (`tuned.json`) and read back by `simulate
//! --params` and scenario files. Only the keys below are read; the file may hold more.

use crate::config::{BodyModel, ControllerKind, SimConfig};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The tuned parameters of a `tuned.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TunedParams {
    /// Velocity gain.
    pub kf: f64,
    /// Velocity scale.
    pub kvc: f64,
    /// Central-difference points.
    pub order: usize,
    /// Position gain (`pd`), when tuned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<f64>,
    /// The controller the parameters were tuned for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<ControllerKind>,
    /// The body model they were tuned for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<BodyModel>,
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
        serde_json::from_str(&text).map_err(|source| ParamsError::Json { path: path.to_path_buf(), source })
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
