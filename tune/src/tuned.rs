//! The `tuned.json` a tuning job writes: its best candidate, the parameters `simulate
//! --params` takes, and a summary of every method run. The type is [`TunedParams`], owned by
//! `mocapsim-sim` (which reads it back) and re-exported here.

use crate::config::{Method, TuneConfig};
use crate::objective::Evaluation;
use crate::outcome::TuneOutcome;
use mocapsim_sim::critical_kp;
pub use mocapsim_sim::{TunedCandidate, TunedMethod, TunedParams};

/// One method's finished search.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodRun {
    /// The method.
    pub method: Method,
    /// What it found.
    pub outcome: TuneOutcome,
    /// Seconds it took.
    pub wall_seconds: f64,
}

/// What the job was, besides its [`TuneConfig`].
#[derive(Debug, Clone, PartialEq)]
pub struct JobFacts {
    /// The captures, as given.
    pub files: Vec<String>,
    /// Worker threads.
    pub threads: usize,
    /// Seconds the whole job took (loading included).
    pub wall_seconds: f64,
}

/// The best evaluation over every method (the first of equals, as Algorithm 1 keeps it).
pub fn best_of_runs(runs: &[MethodRun]) -> Option<&Evaluation> {
    runs.iter().filter_map(|r| r.outcome.best.as_ref()).fold(None, |b, e| if e.beats(b) { Some(e) } else { b })
}

fn candidate(e: &Evaluation) -> TunedCandidate {
    TunedCandidate { kf: e.candidate.kf, kvc: e.candidate.kvc, order: e.candidate.order, mean_sq_err: e.mean_sq_err }
}

/// The `tuned.json` of `runs`, searched under `config` (whose `method` is ignored: each run
/// names its own); `None` when no candidate scored.
pub fn tuned_params(config: &TuneConfig, runs: &[MethodRun], job: JobFacts) -> Option<TunedParams> {
    let best = best_of_runs(runs)?;
    let base = &config.base;
    let evaluations: usize = runs.iter().map(|r| r.outcome.evaluations.len()).sum();
    let searching: f64 = runs.iter().map(|r| r.wall_seconds).sum();
    Some(TunedParams {
        kf: best.candidate.kf,
        kvc: best.candidate.kvc,
        order: best.candidate.order,
        mean_sq_err: best.mean_sq_err,
        evaluations,
        kp: base.kp.or_else(|| base.controller.tracks_pose().then(|| critical_kp(best.candidate.kf))),
        var: best.var,
        controller: Some(base.controller),
        model: Some(base.model),
        files: job.files,
        per_file_mean_sq_err: best.per_file.clone(),
        failed: runs.iter().map(|r| r.outcome.failures()).sum(),
        pruned: runs.iter().map(|r| r.outcome.pruned()).sum(),
        prune: config.prune,
        stopped: runs.iter().any(|r| r.outcome.stopped),
        seed: config.seed,
        points: config.points,
        max_order: config.max_order,
        runs: config.runs,
        step: config.step,
        threads: job.threads,
        wall_seconds: job.wall_seconds,
        simulations_per_second: evaluations as f64 / searching.max(1e-9),
        methods: runs
            .iter()
            .map(|r| TunedMethod {
                method: r.method.name().to_string(),
                evaluations: r.outcome.evaluations.len(),
                failed: r.outcome.failures(),
                pruned: r.outcome.pruned(),
                best: r.outcome.best.as_ref().map(candidate),
                run_bests: r.outcome.run_bests.iter().map(|b| b.as_ref().map(candidate)).collect(),
                stopped: r.outcome.stopped,
                wall_seconds: r.wall_seconds,
            })
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objective::{Candidate, Failure};
    use mocapsim_sim::{ControllerKind, SimConfig};

    fn evaluation(index: usize, kf: f64, err: Option<f64>) -> Evaluation {
        Evaluation {
            index,
            run: 0,
            candidate: Candidate { kf, kvc: 1.25, order: 5 },
            mean_sq_err: err,
            per_file: err.into_iter().collect(),
            var: err.map_or(0.0, |e| e / 10.0),
            failure: err.is_none().then_some(Failure::Diverged { file: 0, frame: 7 }),
        }
    }

    fn method_run(method: Method, evaluations: Vec<Evaluation>) -> MethodRun {
        let mut outcome = TuneOutcome { run_bests: Vec::new(), evaluations, best: None, stopped: false };
        outcome.finish();
        outcome.run_bests.push(outcome.best.clone());
        MethodRun { method, outcome, wall_seconds: 0.5 }
    }

    fn job() -> JobFacts {
        JobFacts { files: vec!["a.bvh".into()], threads: 2, wall_seconds: 1.5 }
    }

    #[test]
    fn written_and_read_back_it_is_the_same_document() {
        let config = TuneConfig { base: SimConfig { controller: ControllerKind::Pd, ..SimConfig::default() }, ..TuneConfig::default() };
        let runs = [
            method_run(Method::MonteCarlo, vec![evaluation(0, 40.0, Some(0.25)), evaluation(1, 41.0, None)]),
            method_run(Method::NelderMead, vec![evaluation(0, 42.0, Some(0.125))]),
        ];
        let doc = tuned_params(&config, &runs, job()).unwrap();
        assert_eq!((doc.kf, doc.mean_sq_err, doc.evaluations, doc.failed), (42.0, Some(0.125), 3, 1));
        assert_eq!(doc.kp, Some(42.0 * 42.0 / 4.0), "pd: Kp = Kf²/4 when no kp is given");
        assert_eq!(doc.simulations_per_second, 3.0);
        let text = doc.to_json().unwrap();
        assert_eq!(TunedParams::from_json(&text).unwrap(), doc);
        let keys: Vec<&str> = text.lines().filter(|l| l.starts_with("  \"")).map(|l| l.trim().split('"').nth(1).unwrap()).collect();
        assert_eq!(keys[..7], ["kf", "kvc", "order", "mean_sq_err", "evaluations", "kp", "var"], "the file's layout");
        assert_eq!(keys.last(), Some(&"methods"));
        assert!(text.contains("\"method\": \"nelder-mead\""), "{text}");
    }

    #[test]
    fn the_paper_law_has_no_kp_and_a_given_kp_is_kept() {
        let runs = [method_run(Method::MonteCarlo, vec![evaluation(0, 40.0, Some(0.25))])];
        let paper = TuneConfig { base: SimConfig { controller: ControllerKind::Paper, ..SimConfig::default() }, ..TuneConfig::default() };
        assert_eq!(tuned_params(&paper, &runs, job()).unwrap().kp, None);
        let given = TuneConfig { base: SimConfig { kp: Some(3.0), ..SimConfig::default() }, ..TuneConfig::default() };
        assert_eq!(tuned_params(&given, &runs, job()).unwrap().kp, Some(3.0));
    }

    #[test]
    fn nothing_to_write_when_every_candidate_failed() {
        let runs = [method_run(Method::MonteCarlo, vec![evaluation(0, 40.0, None)])];
        assert_eq!(tuned_params(&TuneConfig::default(), &runs, job()), None);
    }
}
