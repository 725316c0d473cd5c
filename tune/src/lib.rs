//! Tuning mocapsim's controllers: the paper's Algorithm 1 (a Monte Carlo search over
//! (Kf, Kvc, n)) in parallel with rayon, and a Nelder–Mead search that needs fewer
//! simulations. The objective is ē²ρ (Eq. 4), averaged over every capture given, so a user can
//! tune for generalisation.
//!
//! ```
//! use mocapsim_bvh::{Capture, CaptureOptions};
//! use mocapsim_sim::{ControllerKind, PreparedCapture, SimConfig};
//! use mocapsim_tune::{tune, Control, TuneConfig};
//! use std::sync::atomic::AtomicBool;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
//! let captures = vec![PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap())];
//! let base = SimConfig { controller: ControllerKind::Paper, unit_scale: Some(1.0), frames: Some([1, 40]), ..SimConfig::default() };
//! let config = TuneConfig { base, points: 2, max_order: 5, seed: 7, ..TuneConfig::default() };
//! let stop = AtomicBool::new(false);
//! let outcome = tune(&captures, &config, 2, &Control { stop: &stop, on_evaluation: &|_| {} }).unwrap();
//! assert_eq!(outcome.evaluations.len(), 2 * 2); // points × orders {3, 5}
//! assert!(outcome.best.is_some());
//! ```

mod config;
mod monte_carlo;
mod nelder_mead;
mod objective;
mod outcome;
mod tuned;

pub use config::{DEFAULT_MAX_ORDER, DEFAULT_POINTS, DEFAULT_RUNS, DEFAULT_SEED, DEFAULT_STEP, Method, MethodChoice, TuneConfig, TuneConfigError};
pub use monte_carlo::{MonteCarloTuner, PRUNE_BLOCK, best_of, draw_walk};
pub use nelder_mead::{NelderMeadTuner, REFINED_ORDERS};
pub use objective::{Candidate, Evaluation, Failure, Objective};
pub use outcome::{Control, TuneOutcome};
pub use tuned::{JobFacts, MethodRun, TunedCandidate, TunedMethod, TunedParams, best_of_runs, tuned_params};

use mocapsim_sim::PreparedCapture;

/// The search could not start.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// A setting is wrong.
    #[error(transparent)]
    Config(#[from] TuneConfigError),
    /// The thread pool could not be built.
    #[error("cannot start {threads} worker threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// Why.
        message: String,
    },
    /// No capture to tune on.
    #[error("no capture to tune on")]
    NoCapture,
}

/// Runs `config`'s search over `captures` on a pool of `threads` worker threads.
pub fn tune(captures: &[PreparedCapture], config: &TuneConfig, threads: usize, control: &Control<'_>) -> Result<TuneOutcome, TuneError> {
    config.validate()?;
    if captures.is_empty() {
        return Err(TuneError::NoCapture);
    }
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build().map_err(|e| TuneError::Threads { threads, message: e.to_string() })?;
    let objective = Objective::new(captures, config.base.clone());
    Ok(pool.install(|| match config.method {
        Method::MonteCarlo => MonteCarloTuner::new(objective, config.clone()).run(control),
        Method::NelderMead => NelderMeadTuner::new(objective, config.clone()).run(control),
    }))
}
