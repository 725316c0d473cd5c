//! Scenario files: one TOML file that says everything a run needs, so a result can be
//! reproduced and shared. The keys are those of [`SimConfig`]; anything left out takes the
//! `simulate` default. `params = "tuned.json"` takes the controller's parameters (and the
//! controller and model they were tuned for) from a tuner result, where the file sets none.
//!
//! ```
//! let text = r#"
//! model = "constrained"
//! controller = "paper"
//! kf = 24.1933
//! uncontrolled = ["LeftHand", "LeftFoot"]
//! locked = ["LeftLeg", "LeftHand"]
//! [masses]
//! LeftFoot = 5.0
//! [[scale]]
//! joint = "RightFoot"
//! kv = 1.2
//! frames = [200, 600]
//! "#;
//! let scenario = mocapsim_sim::Scenario::parse(text, std::path::Path::new("zombie.toml")).unwrap();
//! assert_eq!(scenario.config.kf, Some(24.1933));
//! assert_eq!(scenario.config.scale[0].frames, Some([200, 600]));
//! assert_eq!(scenario.label(), "zombie.toml: ");
//! let saved = mocapsim_sim::Scenario::parse(&scenario.to_toml(), &scenario.path).unwrap();
//! assert_eq!(saved, scenario);
//! let err = mocapsim_sim::Scenario::parse("kff = 3", std::path::Path::new("typo.toml")).unwrap_err();
//! assert!(err.to_string().contains("typo.toml") && err.to_string().contains("kff"));
//! ```

use crate::config::SimConfig;
use crate::params::{ParamsError, TunedParams};
use std::path::{Path, PathBuf};

/// A scenario file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The TOML is malformed or has an unknown key or a bad value.
    #[error("{}: {message}", path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// toml's message, with the line, the column and the key.
        message: String,
    },
    /// The `params` file could not be used.
    #[error("{}: params: {source}", path.display())]
    Params {
        /// The scenario file.
        path: PathBuf,
        /// Why.
        source: ParamsError,
    },
}

/// A scenario file read: the run's configuration, its `params` resolved, and the file it came
/// from (which names it in messages).
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The file.
    pub path: PathBuf,
    /// The run's configuration.
    pub config: SimConfig,
}

impl Scenario {
    /// Reads a scenario file and resolves its `params`.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io { path: path.to_path_buf(), source })?;
        Scenario::parse(&text, path)
    }

    /// Parses scenario text; `path` names it in errors and anchors a relative `params`.
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let toml_err = |e: toml::de::Error| ScenarioError::Toml { path: path.to_path_buf(), message: e.to_string().trim_end().to_string() };
        let mut config: SimConfig = toml::from_str(text).map_err(toml_err)?;
        if let Some(params) = config.params.take() {
            let params = path.parent().map_or(params.clone(), |dir| dir.join(&params));
            let tuned = TunedParams::load(&params).map_err(|source| ScenarioError::Params { path: path.to_path_buf(), source })?;
            let keys: toml::Table = toml::from_str(text).map_err(toml_err)?;
            let mut from_tuned = config.clone();
            tuned.apply(&mut from_tuned);
            // What the scenario sets itself wins over the tuned file.
            config.kf = config.kf.or(from_tuned.kf);
            config.kvc = config.kvc.or(from_tuned.kvc);
            config.order = config.order.or(from_tuned.order);
            config.kp = config.kp.or(from_tuned.kp);
            if !keys.contains_key("controller") {
                config.controller = from_tuned.controller;
            }
            if !keys.contains_key("model") {
                config.model = from_tuned.model;
            }
        }
        Ok(Scenario { path: path.to_path_buf(), config })
    }

    /// The prefix of messages about this scenario's settings (`zombie.toml: `).
    pub fn label(&self) -> String {
        format!("{}: ", self.path.display())
    }

    /// The scenario as TOML (its configuration; the path is only where it goes).
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.config).unwrap_or_else(|e| format!("# could not write the scenario: {e}\n"))
    }
}
