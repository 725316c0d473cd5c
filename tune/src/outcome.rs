//! What a search returns, and how callers watch and stop it.

use crate::monte_carlo::best_of;
use crate::objective::{Evaluation, Failure};
use std::sync::atomic::{AtomicBool, Ordering};

/// How a running search reports progress and learns it should stop (Ctrl-C).
pub struct Control<'a> {
    /// Set to stop: candidates not yet started are skipped.
    pub stop: &'a AtomicBool,
    /// Called after every evaluation, from worker threads.
    pub on_evaluation: &'a (dyn Fn(&Evaluation) + Sync),
}

impl Control<'_> {
    /// True once a stop was asked for.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Reports one evaluation.
    pub fn report(&self, e: &Evaluation) {
        (self.on_evaluation)(e);
    }
}

impl std::fmt::Debug for Control<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Control").field("stopped", &self.stopped()).finish()
    }
}

/// Everything a search found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TuneOutcome {
    /// Every evaluated candidate, in the sequential algorithm's order.
    pub evaluations: Vec<Evaluation>,
    /// The best candidate of each run.
    pub run_bests: Vec<Option<Evaluation>>,
    /// The best candidate overall (`None` when every candidate failed).
    pub best: Option<Evaluation>,
    /// True when the search was stopped before it finished.
    pub stopped: bool,
}

impl TuneOutcome {
    /// Sets `best` from the evaluations.
    pub fn finish(&mut self) {
        self.best = best_of(&self.evaluations).cloned();
    }

    /// Number of candidates that diverged, fell or were invalid.
    pub fn failures(&self) -> usize {
        self.evaluations.iter().filter(|e| e.failure.as_ref().is_some_and(Failure::is_failure)).count()
    }

    /// Number of candidates stopped early because they could no longer beat an earlier one
    /// ([`Failure::Pruned`]).
    pub fn pruned(&self) -> usize {
        self.evaluations.iter().filter(|e| e.failure.as_ref().is_some_and(|f| !f.is_failure())).count()
    }

    /// The best error after each evaluation, in order (for convergence plots).
    pub fn best_so_far(&self) -> Vec<Option<f64>> {
        let mut best: Option<f64> = None;
        self.evaluations
            .iter()
            .map(|e| {
                if let Some(v) = e.mean_sq_err {
                    best = Some(best.map_or(v, |b| b.min(v)));
                }
                best
            })
            .collect()
    }
}
