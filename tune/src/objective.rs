//! The objective: ē²ρ (Eq. 4) of a candidate (Kf, Kvc, n), averaged over one or more captures.

use mocapsim_sim::{PreparedCapture, Record, SimConfig, run};
use serde::{Deserialize, Serialize};

/// A point of the search space.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// Velocity gain.
    pub kf: f64,
    /// Velocity scale.
    pub kvc: f64,
    /// Central-difference points.
    pub order: usize,
}

/// Why a candidate has no error value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The bodies flew apart in this capture at this file frame.
    Diverged {
        /// Capture index (in the order given).
        file: usize,
        /// File frame number.
        frame: usize,
    },
    /// The figure fell in this capture at this file frame (`torque` controller only; the run
    /// stopped there, so its error covers fewer frames and must not compete).
    Fell {
        /// Capture index (in the order given).
        file: usize,
        /// File frame number.
        frame: usize,
    },
    /// The parameters are not valid (for instance a Kf that walked below zero).
    Invalid {
        /// Why.
        reason: String,
    },
}

/// A candidate and what it scored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Position in the order of evaluation (the sequential algorithm's order).
    pub index: usize,
    /// Run (from 0).
    pub run: usize,
    /// The point.
    pub candidate: Candidate,
    /// Mean over captures of ē²ρ; `None` when the candidate failed.
    pub mean_sq_err: Option<f64>,
    /// ē²ρ per capture (empty when the candidate failed).
    pub per_file: Vec<f64>,
    /// σ²ρ averaged over captures (0 when the candidate failed).
    pub var: f64,
    /// Why it failed, if it did.
    pub failure: Option<Failure>,
}

impl Evaluation {
    /// True when this one scored and beats `other` (strictly lower error), as Algorithm 1 compares.
    pub fn beats(&self, other: Option<&Evaluation>) -> bool {
        match (self.mean_sq_err, other.and_then(|o| o.mean_sq_err)) {
            (Some(a), Some(b)) => a < b,
            (Some(_), None) => true,
            (None, _) => false,
        }
    }
}

/// The captures and base configuration candidates are scored on.
#[derive(Debug, Clone)]
pub struct Objective<'a> {
    captures: &'a [PreparedCapture],
    base: SimConfig,
}

impl<'a> Objective<'a> {
    /// Scores candidates on `captures` under `base` (its kf, kvc and order are replaced).
    pub fn new(captures: &'a [PreparedCapture], base: SimConfig) -> Self {
        Objective { captures, base }
    }

    /// The longest frame time among the captures (the controller defaults follow it).
    pub fn frame_time(&self) -> f64 {
        self.captures.iter().map(|c| c.frame_time).fold(0.0, f64::max)
    }

    /// The configuration for one candidate.
    pub fn config(&self, c: Candidate) -> SimConfig {
        SimConfig { kf: Some(c.kf), kvc: Some(c.kvc), order: Some(c.order), ..self.base.clone() }
    }

    /// Simulates every capture with `c`.
    pub fn evaluate(&self, index: usize, run_index: usize, c: Candidate) -> Evaluation {
        let mut e = Evaluation { index, run: run_index, candidate: c, mean_sq_err: None, per_file: Vec::new(), var: 0.0, failure: None };
        let config = self.config(c);
        let mut var = 0.0;
        for (file, capture) in self.captures.iter().enumerate() {
            match run(capture, &config, Record::default()) {
                Err(err) => {
                    e.failure = Some(Failure::Invalid { reason: err.to_string() });
                    e.per_file.clear();
                    return e;
                }
                Ok(out) if out.metrics.diverged => {
                    e.failure = Some(Failure::Diverged { file, frame: out.metrics.diverged_at_frame.unwrap_or(0) });
                    e.per_file.clear();
                    return e;
                }
                Ok(out) if out.metrics.fell_at_frame.is_some() && config.controller == mocapsim_sim::ControllerKind::Torque => {
                    e.failure = Some(Failure::Fell { file, frame: out.metrics.fell_at_frame.unwrap_or(0) });
                    e.per_file.clear();
                    return e;
                }
                Ok(out) => {
                    e.per_file.push(out.metrics.mean_sq_err);
                    var += out.metrics.var;
                }
            }
        }
        let n = self.captures.len().max(1) as f64;
        e.mean_sq_err = Some(e.per_file.iter().sum::<f64>() / n);
        e.var = var / n;
        e
    }
}
