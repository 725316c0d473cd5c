//! The objective: ē²ρ (Eq. 4) of a candidate (Kf, Kvc, n), averaged over one or more captures.

use mocapsim_sim::{BOUND_MARGIN, ControllerKind, PreparedCapture, RunOutput, SimConfig, run_bounded};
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
    /// Not a failure: its simulation was stopped in this capture at this file frame, once its
    /// error could no longer beat an earlier candidate's (see [`Objective::evaluate_within`]).
    Pruned {
        /// Capture index (in the order given).
        file: usize,
        /// File frame number it stopped at.
        frame: usize,
        /// What its mean ē²ρ over the captures is at least.
        lower_bound: f64,
    },
}

impl Failure {
    /// True for a candidate that failed (diverged, fell or was invalid), false for a pruned one.
    pub fn is_failure(&self) -> bool {
        !matches!(self, Failure::Pruned { .. })
    }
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
    /// Mean over captures of ē²ρ; `None` when the candidate failed or was pruned.
    pub mean_sq_err: Option<f64>,
    /// ē²ρ per capture (empty when the candidate failed or was pruned).
    pub per_file: Vec<f64>,
    /// σ²ρ averaged over captures (0 when the candidate failed or was pruned).
    pub var: f64,
    /// Why it has no error: it failed, or it was pruned.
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
        self.evaluate_within(index, run_index, c, None)
    }

    /// [`Objective::evaluate`], stopped as soon as the candidate's mean ē²ρ over the captures
    /// is sure to be above `bound` (then it is [`Failure::Pruned`]). A candidate it does not
    /// stop scores exactly what [`Objective::evaluate`] gives it.
    pub fn evaluate_within(&self, index: usize, run_index: usize, c: Candidate, bound: Option<f64>) -> Evaluation {
        let mut e = Evaluation { index, run: run_index, candidate: c, mean_sq_err: None, per_file: Vec::new(), var: 0.0, failure: None };
        let config = self.config(c);
        let n = self.captures.len().max(1) as f64;
        let mut var = 0.0;
        for (file, capture) in self.captures.iter().enumerate() {
            // What this capture's ē²ρ may reach before the mean over all of them passes the
            // bound, with the captures still to come at 0; the margin is taken on the whole
            // (`n·b`), so that a capture carrying a small share of it is not cut by rounding.
            let budget = bound.map_or(f64::INFINITY, |b| n * b * (1.0 + BOUND_MARGIN) - e.per_file.iter().sum::<f64>());
            let out = match run_bounded(capture, &config, budget) {
                Err(err) => Err(Failure::Invalid { reason: err.to_string() }),
                Ok(Err(stopped)) => {
                    let lower_bound = (e.per_file.iter().sum::<f64>() + stopped.lower_bound) / n;
                    Err(Failure::Pruned { file, frame: stopped.frame, lower_bound })
                }
                Ok(Ok(out)) => scored(out, file, config.controller),
            };
            match out {
                Err(failure) => {
                    e.failure = Some(failure);
                    e.per_file.clear();
                    return e;
                }
                Ok(out) => {
                    e.per_file.push(out.metrics.mean_sq_err);
                    var += out.metrics.var;
                }
            }
        }
        e.mean_sq_err = Some(e.per_file.iter().sum::<f64>() / n);
        e.var = var / n;
        e
    }
}

/// A finished run of capture `file`, or why it does not score.
fn scored(out: RunOutput, file: usize, controller: ControllerKind) -> Result<RunOutput, Failure> {
    if out.metrics.diverged {
        return Err(Failure::Diverged { file, frame: out.metrics.diverged_at_frame.unwrap_or(0) });
    }
    // A fallen `torque` figure's run stopped there, so its error covers fewer frames and must
    // not compete.
    match out.metrics.fell_at_frame {
        Some(frame) if controller == ControllerKind::Torque => Err(Failure::Fell { file, frame }),
        _ => Ok(out),
    }
}
