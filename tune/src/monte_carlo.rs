//! The paper's Algorithm 1, a Monte Carlo search over (Kf, Kvc, n).
//!
//! For every point and every order the search simulates, keeps the best (Kf, Kvc, n) by ē²ρ,
//! then moves Kf and Kvc each by a uniform random step in `[-step, step]`. The walk does not
//! depend on the results, so each run's candidates are drawn up front from the seed and
//! evaluated in parallel; choosing the first strictly best candidate in the walk's order makes
//! the answer identical to the sequential algorithm, whatever the thread count.
//!
//! With [`TuneConfig::prune`] (the default) the walk is evaluated in blocks of
//! [`PRUNE_BLOCK`] candidates, after the run's first candidate alone, and a candidate's
//! simulation stops as soon as its ē²ρ is sure to be above the best of the blocks before it
//! ([`Objective::evaluate_within`]). Such a candidate cannot be the first strictly best: an
//! earlier one is at least as good. So the answer is still the sequential algorithm's; the
//! blocks do not depend on the thread count, so neither does which candidates are pruned.

use crate::config::TuneConfig;
use crate::objective::{Candidate, Evaluation, Objective};
use crate::outcome::{Control, TuneOutcome};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Candidates evaluated together between two updates of the pruning bound (a fixed number, so
/// that the pruned candidates are the same on any number of threads).
pub const PRUNE_BLOCK: usize = 32;

/// Draws one run of Algorithm 1's walk from `start`: `points × orders` candidates.
pub fn draw_walk(start: (f64, f64), points: usize, orders: &[usize], step: f64, rng: &mut ChaCha8Rng) -> Vec<Candidate> {
    let (mut kf, mut kvc) = start;
    let mut out = Vec::with_capacity(points * orders.len());
    for _ in 0..points {
        for &order in orders {
            out.push(Candidate { kf, kvc, order });
            kf += rng.random_range(-1.0..=1.0) * step;
            kvc += rng.random_range(-1.0..=1.0) * step;
        }
    }
    out
}

/// The index ranges a run of `len` candidates is evaluated in: all at once, or with `prune`
/// the first alone and then blocks of [`PRUNE_BLOCK`].
fn blocks(len: usize, prune: bool) -> Vec<std::ops::Range<usize>> {
    if !prune {
        return std::iter::once(0..len).collect();
    }
    std::iter::once(0..len.min(1)).chain((1..len).step_by(PRUNE_BLOCK).map(|start| start..(start + PRUNE_BLOCK).min(len))).collect()
}

/// The first strictly best of `evaluations`, in order.
pub fn best_of<'e>(evaluations: impl IntoIterator<Item = &'e Evaluation>) -> Option<&'e Evaluation> {
    evaluations.into_iter().fold(None, |best, e| if e.beats(best) { Some(e) } else { best })
}

/// The Monte Carlo tuner.
#[derive(Debug, Clone)]
pub struct MonteCarloTuner<'a> {
    objective: Objective<'a>,
    config: TuneConfig,
}

impl<'a> MonteCarloTuner<'a> {
    /// A tuner for `objective` with `config`'s seed, points, orders, step and runs.
    pub fn new(objective: Objective<'a>, config: TuneConfig) -> Self {
        MonteCarloTuner { objective, config }
    }

    /// Runs the search on the current rayon pool (see [`crate::tune`] for a pool of N threads).
    pub fn run(&self, control: &Control<'_>) -> TuneOutcome {
        let orders = self.config.orders();
        let mut rng = ChaCha8Rng::seed_from_u64(self.config.seed);
        let mut start = self.config.seed_pair(self.objective.frame_time());
        let mut outcome = TuneOutcome::default();
        for run in 0..self.config.runs {
            let walk = draw_walk(start, self.config.points, &orders, self.config.step, &mut rng);
            let offset = outcome.evaluations.len();
            let mut complete = true;
            for block in blocks(walk.len(), self.config.prune) {
                let bound = if self.config.prune { best_of(&outcome.evaluations[offset..]).and_then(|b| b.mean_sq_err) } else { None };
                let evaluated: Vec<Option<Evaluation>> = walk[block.clone()]
                    .par_iter()
                    .enumerate()
                    .map(|(i, &c)| {
                        if control.stopped() {
                            return None;
                        }
                        let e = self.objective.evaluate_within(offset + block.start + i, run, c, bound);
                        control.report(&e);
                        Some(e)
                    })
                    .collect();
                complete = evaluated.iter().all(Option::is_some);
                outcome.evaluations.extend(evaluated.into_iter().flatten());
                if !complete {
                    break;
                }
            }
            let best = best_of(&outcome.evaluations[offset..]).cloned();
            if let Some(b) = &best {
                start = (b.candidate.kf, b.candidate.kvc);
            }
            outcome.run_bests.push(best);
            if !complete {
                outcome.stopped = true;
                break;
            }
        }
        outcome.finish();
        outcome
    }

    /// Algorithm 1 exactly as written (never pruned): simulate, compare, step — one candidate at a time.
    /// The parallel [`MonteCarloTuner::run`] must give the same answer; this is its reference.
    pub fn run_sequential(&self) -> TuneOutcome {
        let orders = self.config.orders();
        let mut rng = ChaCha8Rng::seed_from_u64(self.config.seed);
        let (mut kf, mut kvc) = self.config.seed_pair(self.objective.frame_time());
        let mut outcome = TuneOutcome::default();
        for run in 0..self.config.runs {
            let mut best: Option<Evaluation> = None;
            for _ in 0..self.config.points {
                for &order in &orders {
                    let e = self.objective.evaluate(outcome.evaluations.len(), run, Candidate { kf, kvc, order });
                    if e.beats(best.as_ref()) {
                        best = Some(e.clone());
                    }
                    outcome.evaluations.push(e);
                    kf += rng.random_range(-1.0..=1.0) * self.config.step;
                    kvc += rng.random_range(-1.0..=1.0) * self.config.step;
                }
            }
            if let Some(b) = &best {
                // The next run starts from this run's best, as the paper chained its runs.
                (kf, kvc) = (b.candidate.kf, b.candidate.kvc);
            }
            outcome.run_bests.push(best);
        }
        outcome.finish();
        outcome
    }
}
