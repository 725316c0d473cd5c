//! What to tune and how.

use crate::nelder_mead::REFINED_ORDERS;
use mocapsim_sim::{ControlParams, ORDERS, SettingError, SimConfig, is_valid_order, valid_orders};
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

/// The methods a tuning job runs: one, or both one after the other (the result is the better).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodChoice {
    /// [`Method::MonteCarlo`] alone.
    #[default]
    MonteCarlo,
    /// [`Method::NelderMead`] alone.
    NelderMead,
    /// Monte Carlo, then Nelder–Mead.
    Both,
}

impl MethodChoice {
    /// The methods, in the order they run.
    pub fn methods(self) -> &'static [Method] {
        match self {
            MethodChoice::MonteCarlo => &[Method::MonteCarlo],
            MethodChoice::NelderMead => &[Method::NelderMead],
            MethodChoice::Both => &[Method::MonteCarlo, Method::NelderMead],
        }
    }
}

/// Default points per run (Algorithm 1's `points`).
pub const DEFAULT_POINTS: usize = 100;

/// Default largest central-difference order: every order the paper uses.
pub const DEFAULT_MAX_ORDER: usize = *ORDERS.end();

/// Default RNG seed.
pub const DEFAULT_SEED: u64 = 0;

/// Default number of chained runs.
pub const DEFAULT_RUNS: usize = 1;

/// Default half-width of the random step of Kf and Kvc (the paper's).
pub const DEFAULT_STEP: f64 = 1.0;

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
    /// Monte Carlo: stop simulating a candidate as soon as it can no longer beat an earlier
    /// candidate of its run (see [`crate::MonteCarloTuner`]); the answer is the same. `false`
    /// scores every candidate to the end (a complete `--log`).
    pub prune: bool,
}

impl Default for TuneConfig {
    fn default() -> Self {
        TuneConfig {
            base: SimConfig::default(),
            seed_kf: None,
            seed_kvc: None,
            points: DEFAULT_POINTS,
            max_order: DEFAULT_MAX_ORDER,
            seed: DEFAULT_SEED,
            runs: DEFAULT_RUNS,
            step: DEFAULT_STEP,
            method: Method::MonteCarlo,
            prune: true,
        }
    }
}

/// A setting that makes no sense.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneConfigError {
    /// The base configuration, with the seed pair as its `kf` and `kvc`, is wrong.
    #[error(transparent)]
    Setting(#[from] SettingError),
    /// A setting of the search itself (`points`, `runs`, `max-order`, `step`) is wrong.
    #[error("{key}: {message}")]
    Search {
        /// The setting, named as the `tune` flag.
        key: &'static str,
        /// What is wrong.
        message: String,
    },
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
        valid_orders().filter(|&n| n <= self.max_order).collect()
    }

    /// How many candidates the search simulates unless stopped (for a progress bar; for
    /// Nelder–Mead an estimate of two simplex evaluations per iteration).
    pub fn expected_evaluations(&self) -> usize {
        let orders = self.orders().len();
        match self.method {
            Method::MonteCarlo => self.runs * self.points * orders,
            Method::NelderMead => self.runs * (orders + REFINED_ORDERS * self.points * 2),
        }
    }

    /// Checks the settings: the base configuration by [`SimConfig::validate`], with the seed
    /// pair in its `kf` and `kvc` (a seed is the first candidate), then the search's own.
    pub fn validate(&self) -> Result<(), TuneConfigError> {
        let first = SimConfig { kf: self.seed_kf.or(self.base.kf), kvc: self.seed_kvc.or(self.base.kvc), ..self.base.clone() };
        first.validate()?;
        let bad = |key, message: String| Err(TuneConfigError::Search { key, message });
        if self.points == 0 {
            return bad("points", "must be at least 1".into());
        }
        if self.runs == 0 {
            return bad("runs", "must be at least 1".into());
        }
        if !is_valid_order(self.max_order) {
            return bad("max-order", format!("must be odd and from {} to {}, got {}", ORDERS.start(), ORDERS.end(), self.max_order));
        }
        if !(self.step.is_finite() && self.step >= 0.0) {
            return bad("step", format!("must be a non-negative number, got {}", self.step));
        }
        Ok(())
    }
}
