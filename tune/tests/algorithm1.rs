//! Algorithm 1 drawn up front and evaluated in parallel gives exactly the sequential
//! algorithm's answer, for any thread count, and so does it with pruning (each pruned candidate
//! really is worse than an earlier one); diverged candidates are recorded and never chosen;
//! chained runs start from the previous run's best; Nelder–Mead beats the walk's best with
//! fewer simulations.

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{ControllerKind, PreparedCapture, SimConfig};
use mocapsim_tune::{Control, Evaluation, Failure, Method, MonteCarloTuner, Objective, TuneConfig, tune};
use std::sync::atomic::AtomicBool;

fn capture(name: &str, frames: [usize; 2]) -> (PreparedCapture, SimConfig) {
    let path = format!("{}/../fixtures/bvh/{name}", env!("CARGO_MANIFEST_DIR"));
    let c = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
    // The paper's setting: its law, simulated in BVH units.
    let base = SimConfig { controller: ControllerKind::Paper, unit_scale: Some(1.0), frames: Some(frames), ..SimConfig::default() };
    (c, base)
}

fn key(e: &Evaluation) -> (u64, u64, usize, Option<u64>) {
    (e.candidate.kf.to_bits(), e.candidate.kvc.to_bits(), e.candidate.order, e.mean_sq_err.map(f64::to_bits))
}

fn run(captures: &[PreparedCapture], config: &TuneConfig, threads: usize) -> mocapsim_tune::TuneOutcome {
    let stop = AtomicBool::new(false);
    tune(captures, config, threads, &Control { stop: &stop, on_evaluation: &|_| {} }).unwrap()
}

#[test]
fn parallel_equals_sequential_for_any_thread_count() {
    let (c, base) = capture("141_02.bvh", [1, 60]);
    let captures = vec![c];
    let config = TuneConfig { base, points: 6, max_order: 7, seed: 42, runs: 2, step: 4.0, prune: false, ..TuneConfig::default() };
    let sequential = MonteCarloTuner::new(Objective::new(&captures, config.base.clone()), config.clone()).run_sequential();
    assert_eq!(sequential.evaluations.len(), 2 * 6 * 3);
    for threads in [1, 2, 3] {
        let parallel = run(&captures, &config, threads);
        let a: Vec<_> = parallel.evaluations.iter().map(key).collect();
        let b: Vec<_> = sequential.evaluations.iter().map(key).collect();
        assert_eq!(a, b, "{threads} threads");
        assert_eq!(parallel.best.as_ref().map(key), sequential.best.as_ref().map(key), "{threads} threads");
    }
    // The second run starts from the first run's best pair.
    let first_best = sequential.run_bests[0].as_ref().unwrap();
    let second_start = &sequential.evaluations[6 * 3];
    assert_eq!((second_start.candidate.kf, second_start.candidate.kvc), (first_best.candidate.kf, first_best.candidate.kvc));
    assert!(sequential.run_bests[1].as_ref().unwrap().mean_sq_err <= first_best.mean_sq_err);
}

/// Checks a pruned search of `captures` under `config` against the sequential, unpruned
/// algorithm: the same answers, and every pruned candidate worse than an earlier one of its run.
fn check_pruning(captures: &[PreparedCapture], config: &TuneConfig) {
    assert!(config.prune, "pruning is the default");
    let sequential = MonteCarloTuner::new(Objective::new(captures, config.base.clone()), config.clone()).run_sequential();
    let pruned = run(captures, config, 2);
    assert_eq!(pruned.evaluations.len(), sequential.evaluations.len());
    assert_eq!(pruned.best.as_ref().map(key), sequential.best.as_ref().map(key));
    let bests = |o: &mocapsim_tune::TuneOutcome| o.run_bests.iter().map(|b| b.as_ref().map(key)).collect::<Vec<_>>();
    assert_eq!(bests(&pruned), bests(&sequential));
    assert!(pruned.pruned() > 0, "this walk has candidates worse than its seed");
    assert!(pruned.pruned() < pruned.evaluations.len());
    for (p, s) in pruned.evaluations.iter().zip(&sequential.evaluations) {
        assert_eq!((p.index, p.run, p.candidate), (s.index, s.run, s.candidate));
        let Some(Failure::Pruned { lower_bound, .. }) = p.failure else {
            // Not pruned: scored (or failed) exactly as the whole simulation does.
            assert_eq!(key(p), key(s), "candidate {}", p.index);
            continue;
        };
        // The bound it was stopped at is below its whole error, which an earlier candidate of
        // its run beats or equals.
        let earlier = sequential.evaluations[..s.index].iter().filter(|e| e.run == s.run).filter_map(|e| e.mean_sq_err).fold(f64::INFINITY, f64::min);
        if let Some(whole) = s.mean_sq_err {
            assert!(lower_bound <= whole * (1.0 + 1e-9), "candidate {}: bound {lower_bound} above its error {whole}", p.index);
            assert!(whole >= earlier, "candidate {}: {whole} would have beaten {earlier}", p.index);
        }
        assert!(lower_bound > earlier, "candidate {}: stopped at {lower_bound}, not above {earlier}", p.index);
    }
    // Which candidates are pruned does not depend on the thread count.
    for threads in [1, 3] {
        let other = run(captures, config, threads);
        let a: Vec<_> = other.evaluations.iter().map(|e| (key(e), e.failure.clone())).collect();
        let b: Vec<_> = pruned.evaluations.iter().map(|e| (key(e), e.failure.clone())).collect();
        assert_eq!(a, b, "{threads} threads");
    }
}

#[test]
fn pruning_keeps_the_answer_and_prunes_only_candidates_worse_than_an_earlier_one() {
    let (c, base) = capture("141_02.bvh", [1, 60]);
    // Enough points for blocks after the first (1 + 32 + …), and steps wide enough to reach
    // candidates far worse than the seed.
    check_pruning(&[c], &TuneConfig { base, points: 14, max_order: 7, seed: 42, runs: 2, step: 4.0, ..TuneConfig::default() });
}

#[test]
fn pruning_keeps_the_answer_over_two_captures_and_chained_runs() {
    let (a, base) = capture("141_02.bvh", [1, 40]);
    let (b, _) = capture("12_01.bvh", [1, 40]);
    // Each capture gets what the mean over both leaves it: a bound applied to one capture alone
    // would stop candidates that could still win (caught here).
    check_pruning(&[a, b], &TuneConfig { base, points: 12, max_order: 5, seed: 7, runs: 3, step: 1.0, ..TuneConfig::default() });
}

#[test]
fn a_later_runs_bound_comes_from_that_run_alone() {
    let (c, base) = capture("141_02.bvh", [1, 40]);
    // From a poor seed (Kf 15) the first run's best is better than the later runs' seeds: a
    // bound taken from earlier runs would stop a later run's candidate that beats everything
    // before it in its own run (caught here).
    check_pruning(&[c], &TuneConfig { base, seed_kf: Some(15.0), points: 12, max_order: 7, seed: 4, runs: 3, step: 2.0, ..TuneConfig::default() });
}

#[test]
fn diverged_candidates_are_recorded_and_never_chosen() {
    let (c, base) = capture("02_01.bvh", [1, 120]);
    let captures = vec![c];
    // A walk from a stable pair (Kf 200 is below the paper's law's limit of 2/h = 240 at 120 fps)
    // with steps so wide that its later candidates, with Kvc at −49 and below, fly apart.
    // Unpruned, so that every failing candidate runs until it fails.
    let config = TuneConfig { base, seed_kf: Some(200.0), points: 4, max_order: 3, step: 60.0, seed: 3, prune: false, ..TuneConfig::default() };
    let outcome = run(&captures, &config, 2);
    assert!(outcome.failures() > 0);
    assert!(outcome.failures() < outcome.evaluations.len(), "this walk reaches stable candidates too");
    let best = outcome.best.as_ref().expect("a best among the stable candidates");
    assert!(best.failure.is_none() && best.mean_sq_err.is_some());
    // The best is the lowest error among the candidates that did not fail.
    let stable = outcome.evaluations.iter().filter(|e| e.failure.is_none());
    let lowest = stable.filter_map(|e| e.mean_sq_err).fold(f64::INFINITY, f64::min);
    assert_eq!(best.mean_sq_err.map(f64::to_bits), Some(lowest.to_bits()));
    let all_bad = TuneConfig { seed_kf: Some(5000.0), step: 0.0, ..config };
    let outcome = run(&captures, &all_bad, 2);
    assert_eq!(outcome.failures(), outcome.evaluations.len());
    assert!(outcome.best.is_none());
}

#[test]
fn the_mean_over_captures_is_the_objective() {
    let (a, base) = capture("141_02.bvh", [1, 40]);
    let (b, _) = capture("12_01.bvh", [1, 40]);
    let both = vec![a.clone(), b.clone()];
    let config = TuneConfig { base, points: 1, max_order: 3, ..TuneConfig::default() };
    let e = &run(&both, &config, 2).evaluations[0];
    let single = |c: PreparedCapture| run(&[c], &config, 1).evaluations[0].mean_sq_err.unwrap();
    let expected = (single(a) + single(b)) / 2.0;
    assert_eq!(e.mean_sq_err.unwrap().to_bits(), expected.to_bits());
}

#[test]
fn nelder_mead_beats_the_walk_with_fewer_simulations() {
    let (c, base) = capture("141_02.bvh", [1, 112]);
    let captures = vec![c];
    let mc = run(&captures, &TuneConfig { base: base.clone(), points: 30, max_order: 9, seed: 1, ..TuneConfig::default() }, 2);
    let nm = run(&captures, &TuneConfig { base, points: 20, max_order: 9, method: Method::NelderMead, ..TuneConfig::default() }, 2);
    assert!(nm.evaluations.len() < mc.evaluations.len(), "{} vs {}", nm.evaluations.len(), mc.evaluations.len());
    let (m, n) = (mc.best.unwrap().mean_sq_err.unwrap(), nm.best.unwrap().mean_sq_err.unwrap());
    assert!(n < m, "Nelder–Mead {n} vs Monte Carlo {m}");
}
