//! What to tune and how.

use mocapsim_sim::{ControlParams, SimConfig, ORDERS};
use serde::{Deserialize, Serialize};

/// The search method.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's Algorithm 1: a seeded random walk over (Kf, Kvc), every order at every point.
    #[default]
    MonteCarlo,
    /// Every order at the seed, then a Nelder–Mead simplex over (Kf, Kvc) on the best orders.
    NelderMead,
}

impl Method {
    /// `monte-carlo` or `nelder-mead`.
    pub fn name(self) -> &'static str {
        match self {
            Method::MonteCarlo => "monte-carlo",
            Method::NelderMead => "nelder-mead",
        }
    }
}

/// A tuning job: the base configuration (model, controller, everything but the tuned
/// parameters) and the search's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneConfig {
    /// Everything a simulation needs besides (Kf, Kvc, n).
    pub base: SimConfig,
    /// The seed pair's Kf; `None` takes the controller's default.
    pub seed_kf: Option<f64>,
    /// The seed pair's Kvc; `None` takes the controller's default.
    pub seed_kvc: Option<f64>,
    /// Points per run (Algorithm 1's `points`); for Nelder–Mead, the iteration budget per order.
    pub points: usize,
    /// Largest central-difference order; every odd order from 3 is tried.
    pub max_order: usize,
    /// RNG seed.
    pub seed: u64,
    /// Chained runs, each seeded with the previous run's best.
    pub runs: usize,
    /// Half-width of the uniform random step of Kf and Kvc (the paper's is 1).
    pub step: f64,
    /// The method.
    pub method: Method,
}

impl Default for TuneConfig {
    fn default() -> Self {
        TuneConfig { base: SimConfig::default(), seed_kf: None, seed_kvc: None, points: 100, max_order: 19, seed: 0, runs: 1, step: 1.0, method: Method::MonteCarlo }
    }
}

/// A setting that makes no sense.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct TuneConfigError {
    /// The setting.
    pub key: &'static str,
    /// What is wrong.
    pub message: String,
}

impl TuneConfig {
    /// The seed pair (Kf, Kvc): as given, else the controller's defaults (those `simulate` uses
    /// for a capture stepped every `frame_time` seconds).
    pub fn seed_pair(&self, frame_time: f64) -> (f64, f64) {
        let d: ControlParams = self.base.control_params(frame_time);
        (self.seed_kf.unwrap_or(d.kf), self.seed_kvc.unwrap_or(d.kvc))
    }

    /// The odd orders 3..=max_order.
    pub fn orders(&self) -> Vec<usize> {
        (*ORDERS.start()..=self.max_order).step_by(2).collect()
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), TuneConfigError> {
        let bad = |key, message: String| Err(TuneConfigError { key, message });
        if self.points == 0 {
            return bad("points", "must be at least 1".into());
        }
        if self.runs == 0 {
            return bad("runs", "must be at least 1".into());
        }
        if self.max_order % 2 == 0 || !ORDERS.contains(&self.max_order) {
            return bad("max-order", format!("must be odd and from 3 to 19, got {}", self.max_order));
        }
        if !(self.step.is_finite() && self.step >= 0.0) {
            return bad("step", format!("must be a non-negative number, got {}", self.step));
        }
        if let Some(kf) = self.seed_kf.filter(|k| !(k.is_finite() && *k > 0.0)) {
            return bad("kf", format!("the seed Kf must be positive, got {kf}"));
        }
        if let Some(kvc) = self.seed_kvc.filter(|k| !k.is_finite()) {
            return bad("kvc", format!("the seed Kvc must be finite, got {kvc}"));
        }
        Ok(())
    }
}
