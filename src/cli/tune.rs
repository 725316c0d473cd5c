//! `mocapsim tune`: the paper's Algorithm 1 (or Nelder–Mead) over one or more captures.

use super::CliError;
use super::capture_args::{PositionChannelsArg, TPoseArg};
use super::csv_out::{CsvRow, write_csv};
use super::numbers::{Exact, exact};
use super::sim_args::SimArgs;
use indicatif::{ProgressBar, ProgressStyle};
use mocapsim::output::{Overwrite, write_bytes, write_file};
use mocapsim::plot::{LinePlot, Series};
use mocapsim::sim::{CaptureSource, PreparedCapture};
use mocapsim::tune::{
    Control, DEFAULT_MAX_ORDER, DEFAULT_POINTS, DEFAULT_RUNS, DEFAULT_SEED, DEFAULT_STEP, Evaluation, Failure, JobFacts, Method, MethodChoice,
    MethodRun, TuneConfig, TuneConfigError, TuneOutcome, tune, tuned_params,
};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Search methods on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// The paper's Algorithm 1.
    MonteCarlo,
    /// An order scan, then Nelder–Mead on (Kf, Kvc) for the best orders.
    NelderMead,
    /// Both, one after the other (the result is the better; `--plot` compares them).
    Both,
}

impl From<MethodArg> for MethodChoice {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::MonteCarlo => MethodChoice::MonteCarlo,
            MethodArg::NelderMead => MethodChoice::NelderMead,
            MethodArg::Both => MethodChoice::Both,
        }
    }
}

/// Arguments of `mocapsim tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// The captures; the objective is the mean of ē²ρ over them.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Points per run (Algorithm 1); for Nelder–Mead, iterations per refined order.
    #[arg(long, default_value_t = DEFAULT_POINTS)]
    pub points: usize,
    /// Largest central-difference order; every odd order from 3 is tried.
    #[arg(long, default_value_t = DEFAULT_MAX_ORDER)]
    pub max_order: usize,
    /// Random seed of the walk.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// Chained runs, each seeded with the previous run's best.
    #[arg(long, default_value_t = DEFAULT_RUNS)]
    pub runs: usize,
    /// Half-width of the random step of Kf and Kvc.
    #[arg(long, default_value_t = DEFAULT_STEP)]
    pub step: f64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Search method.
    #[arg(long, value_enum, default_value_t = MethodArg::MonteCarlo)]
    pub method: MethodArg,
    /// Monte Carlo: simulate every candidate to the end, even one that can no longer beat an
    /// earlier candidate (by default its simulation stops there; the answer is the same, and
    /// the log then has its error in full rather than a lower bound).
    #[arg(long)]
    pub exhaustive: bool,
    /// Write the best parameters and their metrics as JSON.
    #[arg(long, value_name = "tuned.json")]
    pub out: PathBuf,
    /// Write every evaluated candidate as CSV.
    #[arg(long, value_name = "points.csv")]
    pub log: Option<PathBuf>,
    /// Plot the best error against the number of simulations (PNG).
    #[arg(long, value_name = "convergence.png")]
    pub plot: Option<PathBuf>,
    /// How position channels combine with the joints' OFFSETs [default: auto].
    #[arg(long, value_enum)]
    pub position_channels: Option<PositionChannelsArg>,
    /// Keep or drop a leading T-pose frame [default: auto].
    #[arg(long, value_enum)]
    pub tpose: Option<TPoseArg>,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
}

fn load_captures(args: &TuneArgs, config: &mocapsim::sim::SimConfig) -> Result<Vec<PreparedCapture>, CliError> {
    args.files
        .iter()
        .map(|f| {
            let source = CaptureSource {
                position_channels: args.position_channels.map(Into::into),
                tpose: args.tpose.map(Into::into),
                ..CaptureSource::new(f)
            };
            Ok(source.load(config)?.prepared)
        })
        .collect()
}

/// One row of `--log`: one evaluated candidate.
#[derive(Serialize)]
struct PointRow {
    method: &'static str,
    index: usize,
    run: usize,
    kf: Exact,
    kvc: Exact,
    order: usize,
    mean_sq_err: Option<Exact>,
    var: Exact,
    status: &'static str,
    failed_file: Option<usize>,
    failed_frame: Option<usize>,
    lower_bound: Option<Exact>,
}

impl CsvRow for PointRow {
    const HEADER: &'static str = "method,index,run,kf,kvc,order,mean_sq_err,var,status,failed_file,failed_frame,lower_bound";
}

fn point_row(method: Method, e: &Evaluation) -> PointRow {
    let (status, failed_file, failed_frame) = match &e.failure {
        None => ("ok", None, None),
        Some(Failure::Diverged { file, frame }) => ("diverged", Some(*file), Some(*frame)),
        Some(Failure::Fell { file, frame }) => ("fell", Some(*file), Some(*frame)),
        Some(Failure::Invalid { .. }) => ("invalid", None, None),
        Some(Failure::Pruned { file, frame, .. }) => ("pruned", Some(*file), Some(*frame)),
    };
    let lower_bound = match &e.failure {
        Some(Failure::Pruned { lower_bound, .. }) => Some(Exact(*lower_bound)),
        _ => None,
    };
    PointRow {
        method: method.name(),
        index: e.index,
        run: e.run,
        kf: Exact(e.candidate.kf),
        kvc: Exact(e.candidate.kvc),
        order: e.candidate.order,
        mean_sq_err: e.mean_sq_err.map(Exact),
        var: Exact(e.var),
        status,
        failed_file,
        failed_frame,
        lower_bound,
    }
}

fn write_log(path: &Path, outcomes: &[(Method, &TuneOutcome)], overwrite: Overwrite, inputs: &[&Path]) -> Result<(), CliError> {
    let rows = outcomes.iter().flat_map(|(method, outcome)| outcome.evaluations.iter().map(|e| point_row(*method, e)));
    write_file(path, overwrite, inputs, |w| write_csv(w, rows))?;
    Ok(())
}

fn convergence_plot(outcomes: &[(Method, &TuneOutcome)], title: &str) -> LinePlot {
    let series = outcomes
        .iter()
        .map(|(m, o)| {
            let points = o.best_so_far().iter().enumerate().filter_map(|(i, b)| b.map(|v| ((i + 1) as f64, v))).collect();
            Series::new(m.name(), points)
        })
        .collect();
    LinePlot {
        title: format!("Best ē²ρ against simulations: {title}"),
        x_label: "simulations".into(),
        y_label: "best mean squared error (BVH units²)".into(),
        series,
        log_y: true,
    }
}

/// Runs `mocapsim tune`.
pub fn run_tune(args: TuneArgs) -> Result<(), CliError> {
    let started = Instant::now();
    if args.sim.order.is_some() {
        return Err(CliError::BadInput("--order: tune searches the order itself; use --max-order".into()));
    }
    let base = args.sim.config()?;
    let job = TuneConfig {
        base,
        seed_kf: args.sim.kf,
        seed_kvc: args.sim.kvc,
        points: args.points,
        max_order: args.max_order,
        seed: args.seed,
        runs: args.runs,
        step: args.step,
        method: Method::MonteCarlo,
        prune: !args.exhaustive,
    };
    job.validate().map_err(|e| match e {
        TuneConfigError::Setting(e) => CliError::BadInput(format!("{}{e}", args.sim.source())),
        TuneConfigError::Search { .. } => CliError::BadInput(format!("--{e}")),
    })?;
    let captures = load_captures(&args, &job.base)?;
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let overwrite = Overwrite::if_forced(args.force);
    if overwrite == Overwrite::Refuse {
        for p in [Some(&args.out), args.log.as_ref(), args.plot.as_ref()].into_iter().flatten() {
            if p.exists() {
                return Err(CliError::BadInput(format!("{}: already exists (use --force to replace it)", p.display())));
            }
        }
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        // A second Ctrl-C while the best result is being written is ignored; it is quick.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let mut runs: Vec<MethodRun> = Vec::new();
    for &method in MethodChoice::from(args.method).methods() {
        let config = TuneConfig { method, ..job.clone() };
        let bar = ProgressBar::new(config.expected_evaluations() as u64);
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} sims, {per_sec}, ETA {eta}, best ē²ρ {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_prefix(method.name());
        let best = Mutex::new(f64::INFINITY);
        let on_evaluation = |e: &Evaluation| {
            if let Some(v) = e.mean_sq_err
                && let Ok(mut b) = best.lock()
                && v < *b
            {
                *b = v;
                bar.set_message(format!("{v:.6}"));
            }
            bar.inc(1);
        };
        let t0 = Instant::now();
        let outcome = tune(&captures, &config, threads, &Control { stop: &stop, on_evaluation: &on_evaluation })
            .map_err(|e| CliError::BadInput(e.to_string()))?;
        bar.finish_and_clear();
        let seconds = t0.elapsed().as_secs_f64();
        eprintln!(
            "{}: {} simulations in {:.2} s ({:.1}/s) on {threads} thread(s){}",
            method.name(),
            outcome.evaluations.len(),
            seconds,
            outcome.evaluations.len() as f64 / seconds,
            if outcome.stopped { ", stopped" } else { "" }
        );
        runs.push(MethodRun { method, outcome, wall_seconds: seconds });
        if stop.load(Ordering::Relaxed) {
            break;
        }
    }
    let inputs: Vec<&Path> = args.files.iter().map(PathBuf::as_path).chain(args.sim.scenario.as_deref()).chain(args.sim.params.as_deref()).collect();
    let views: Vec<(Method, &TuneOutcome)> = runs.iter().map(|r| (r.method, &r.outcome)).collect();
    if let Some(path) = &args.log {
        write_log(path, &views, overwrite, &inputs)?;
    }
    if let Some(path) = &args.plot {
        let title = args
            .files
            .iter()
            .map(|f| f.file_name().map_or_else(|| f.display().to_string(), |n| n.to_string_lossy().into_owned()))
            .collect::<Vec<_>>()
            .join(", ");
        let png = convergence_plot(&views, &title).to_png(1000, 560).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
        write_bytes(path, overwrite, &inputs, &png)?;
    }
    let facts =
        JobFacts { files: args.files.iter().map(|f| f.display().to_string()).collect(), threads, wall_seconds: started.elapsed().as_secs_f64() };
    let Some(doc) = tuned_params(&job, &runs, facts) else {
        let failed: usize = runs.iter().map(|r| r.outcome.failures()).sum();
        return Err(CliError::Failed(format!(
            "every one of the {failed} candidates diverged or was invalid; try a smaller --step or another seed pair (--kf, --kvc)"
        )));
    };
    let text = doc.to_json().map_err(|e| CliError::Failed(e.to_string()))?;
    write_bytes(&args.out, overwrite, &inputs, text.as_bytes())?;
    println!(
        "best: kf {} kvc {} order {} → ē²ρ {:.6} BVH units² ({} simulations, {} failed, {} stopped early as unable to beat an earlier one){}",
        exact(doc.kf),
        exact(doc.kvc),
        doc.order,
        doc.mean_sq_err.unwrap_or(f64::NAN),
        doc.evaluations,
        doc.failed,
        doc.pruned,
        if doc.stopped { "; stopped early by Ctrl-C, best so far written" } else { "" }
    );
    println!("wrote {}", args.out.display());
    if doc.stopped {
        return Err(CliError::Interrupted("stopped by Ctrl-C; the best result so far was written".into()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::csv_out::serde_header;

    #[test]
    fn the_log_header_is_the_row_fields() {
        let e = Exact(0.0);
        let row = PointRow {
            method: "",
            index: 0,
            run: 0,
            kf: e,
            kvc: e,
            order: 3,
            mean_sq_err: None,
            var: e,
            status: "",
            failed_file: None,
            failed_frame: None,
            lower_bound: None,
        };
        assert_eq!(serde_header(row), PointRow::HEADER);
    }
}
