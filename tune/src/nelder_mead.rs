//! A search that needs fewer simulations than the Monte Carlo walk: every order is scored at
//! the seed pair, then a Nelder–Mead simplex (argmin's) refines (Kf, Kvc) for each of the
//! best orders. The refinements run in parallel; each is deterministic, so the answer does not
//! depend on the thread count.

use crate::config::TuneConfig;
use crate::monte_carlo::best_of;
use crate::objective::{Candidate, Evaluation, Objective};
use crate::outcome::{Control, TuneOutcome};
use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use std::sync::Mutex;

/// Orders refined after the scan.
pub const REFINED_ORDERS: usize = 2;

/// Cost the simplex sees for a failed candidate (it only compares costs).
const FAILED: f64 = 1e300;

/// Initial simplex size relative to the seed (Kf) and absolute (Kvc, floored).
const SIMPLEX_KF: f64 = 0.25;
const SIMPLEX_KVC: f64 = 0.25;

struct SimplexCost<'a, 'c> {
    objective: &'a Objective<'a>,
    order: usize,
    log: &'a Mutex<Vec<Evaluation>>,
    control: &'a Control<'c>,
}

impl CostFunction for SimplexCost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Self::Param) -> Result<f64, Error> {
        if self.control.stopped() {
            return Err(Error::msg("stopped"));
        }
        let e = self.objective.evaluate(0, 0, Candidate { kf: p[0], kvc: p[1], order: self.order });
        self.control.report(&e);
        let cost = e.mean_sq_err.unwrap_or(FAILED);
        self.log.lock().map_err(|_| Error::msg("log poisoned"))?.push(e);
        Ok(cost)
    }
}

/// The Nelder–Mead tuner.
#[derive(Debug, Clone)]
pub struct NelderMeadTuner<'a> {
    objective: Objective<'a>,
    config: TuneConfig,
}

impl<'a> NelderMeadTuner<'a> {
    /// A tuner for `objective`; `config.points` is the iteration budget per refined order.
    pub fn new(objective: Objective<'a>, config: TuneConfig) -> Self {
        NelderMeadTuner { objective, config }
    }

    fn refine(&self, start: (f64, f64), order: usize, control: &Control<'_>) -> Vec<Evaluation> {
        let log = Mutex::new(Vec::new());
        let cost = SimplexCost { objective: &self.objective, order, log: &log, control };
        let (kf, kvc) = start;
        let dkvc = SIMPLEX_KVC * kvc.abs().max(1.0);
        let simplex = vec![vec![kf, kvc], vec![kf * (1.0 + SIMPLEX_KF), kvc], vec![kf, kvc + dkvc]];
        if let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-12) {
            let max_iters = self.config.points as u64;
            // A stop (Ctrl-C) ends the run with an error; what was evaluated is still logged.
            let _ = Executor::new(cost, solver).configure(|s| s.max_iters(max_iters)).run();
        }
        log.into_inner().unwrap_or_default()
    }

    /// Runs the search on the current rayon pool.
    pub fn run(&self, control: &Control<'_>) -> TuneOutcome {
        let orders = self.config.orders();
        let mut start = self.config.seed_pair(self.objective.frame_time());
        let mut outcome = TuneOutcome::default();
        for run in 0..self.config.runs {
            let scan: Vec<Option<Evaluation>> = orders
                .par_iter()
                .map(|&order| {
                    if control.stopped() {
                        return None;
                    }
                    let e = self.objective.evaluate(0, run, Candidate { kf: start.0, kvc: start.1, order });
                    control.report(&e);
                    Some(e)
                })
                .collect();
            let mut scan: Vec<Evaluation> = scan.into_iter().flatten().collect();
            let mut ranked: Vec<&Evaluation> = scan.iter().filter(|e| e.mean_sq_err.is_some()).collect();
            ranked.sort_by(|a, b| a.mean_sq_err.partial_cmp(&b.mean_sq_err).unwrap_or(std::cmp::Ordering::Equal));
            let chosen: Vec<usize> = ranked.iter().take(REFINED_ORDERS).map(|e| e.candidate.order).collect();
            let refined: Vec<Vec<Evaluation>> = chosen.par_iter().map(|&order| self.refine(start, order, control)).collect();
            let mut evaluations = std::mem::take(&mut scan);
            evaluations.extend(refined.into_iter().flatten());
            let offset = outcome.evaluations.len();
            for (i, e) in evaluations.iter_mut().enumerate() {
                e.index = offset + i;
                e.run = run;
            }
            outcome.evaluations.extend(evaluations);
            let best = best_of(&outcome.evaluations[offset..]).cloned();
            if let Some(b) = &best {
                start = (b.candidate.kf, b.candidate.kvc);
            }
            outcome.run_bests.push(best);
            if control.stopped() {
                outcome.stopped = true;
                break;
            }
        }
        outcome.finish();
        outcome
    }
}
