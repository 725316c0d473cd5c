//! `mocapsim compare`: how the forces and torques on each body change between two scenarios
//! (the paper's Table 3).

use super::CliError;
use super::capture_args::CaptureArgs;
use super::csv_out::{CsvRow, write_csv};
use super::numbers::Exact;
use super::simulate::simulate_capture;
use mocapsim::output::{Overwrite, write_bytes, write_file};
use mocapsim::sim::forces::{JointDiff, compare_runs};
use mocapsim::sim::{LengthUnit, Record, Scenario, SimulatedRun};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `mocapsim compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The reference scenario (TOML).
    pub base: PathBuf,
    /// The scenario compared with it.
    pub other: PathBuf,
    #[command(flatten)]
    pub capture: CaptureArgs,
    /// Write the comparison as JSON (`joints`: `{name, force_sq_diff, torque_sq_diff}`).
    #[arg(long, value_name = "cmp.json")]
    pub out: Option<PathBuf>,
    /// Write the comparison as CSV `joint,force_sq_diff,torque_sq_diff`.
    #[arg(long, value_name = "cmp.csv")]
    pub csv: Option<PathBuf>,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
}

#[derive(Serialize)]
struct CompareDoc<'a> {
    file: String,
    base: String,
    other: String,
    frames: usize,
    force_unit: String,
    torque_unit: String,
    joints: &'a [JointDiff],
}

/// One row of `--csv`: one joint's differences.
#[derive(Serialize)]
struct CompareRow<'a> {
    joint: &'a str,
    force_sq_diff: Exact,
    torque_sq_diff: Exact,
}

impl CsvRow for CompareRow<'_> {
    const HEADER: &'static str = "joint,force_sq_diff,torque_sq_diff";
}

/// A scenario file, its settings checked before any capture is read.
fn load_scenario(path: &Path) -> Result<Scenario, CliError> {
    let scenario = Scenario::load(path).map_err(|e| CliError::BadInput(e.to_string()))?;
    scenario.config.validate().map_err(|e| CliError::BadInput(format!("{}{e}", scenario.label())))?;
    Ok(scenario)
}

fn simulate(args: &CompareArgs, scenario: &Scenario) -> Result<SimulatedRun, CliError> {
    simulate_capture(&args.capture, &scenario.config, Record { momenta: true, ..Record::default() }, &scenario.label())
}

/// Runs `mocapsim compare`.
pub fn run_compare(args: CompareArgs) -> Result<(), CliError> {
    let scenarios = [load_scenario(&args.base)?, load_scenario(&args.other)?];
    let a = simulate(&args, &scenarios[0])?;
    let b = simulate(&args, &scenarios[1])?;
    let dt = a.loaded.prepared.frame_time;
    let diffs = compare_runs(&a.output, &b.output, &a.loaded.prepared.names, dt).map_err(CliError::BadInput)?;
    let (force_unit, torque_unit) = match a.output.info.length_unit {
        LengthUnit::Metre => ("N".to_string(), "N·m".to_string()),
        LengthUnit::BvhUnit => ("kg·unit/s²".to_string(), "kg·unit²/s²".to_string()),
    };
    let frames = a.output.momenta.len().min(b.output.momenta.len()).saturating_sub(1);
    println!(
        "{} vs {} on {} ({frames} frames; forces in {force_unit}, torques in {torque_unit})",
        args.base.display(),
        args.other.display(),
        args.capture.file.display()
    );
    println!("{:<22} {:>16} {:>16}", "joint", "F̄² diff", "τ̄² diff");
    for d in &diffs {
        println!("{:<22} {:>16.6} {:>16.6}", d.name, d.force_sq_diff, d.torque_sq_diff);
    }
    for (name, run) in [(&args.base, &a.output), (&args.other, &b.output)] {
        if let Some(f) = run.metrics.diverged_at_frame {
            eprintln!("warning: {} diverged at frame {f}; compared over the frames before it", name.display());
        }
    }
    let overwrite = Overwrite::if_forced(args.force);
    let inputs = [args.base.as_path(), args.other.as_path(), args.capture.file.as_path()];
    if let Some(path) = &args.out {
        let doc = CompareDoc {
            file: args.capture.file.display().to_string(),
            base: args.base.display().to_string(),
            other: args.other.display().to_string(),
            frames,
            force_unit,
            torque_unit,
            joints: &diffs,
        };
        let text = serde_json::to_string_pretty(&doc).map_err(|e| CliError::Failed(e.to_string()))?;
        write_bytes(path, overwrite, &inputs, format!("{text}\n").as_bytes())?;
    }
    if let Some(path) = &args.csv {
        let rows =
            diffs.iter().map(|d| CompareRow { joint: &d.name, force_sq_diff: Exact(d.force_sq_diff), torque_sq_diff: Exact(d.torque_sq_diff) });
        write_file(path, overwrite, &inputs, |w| write_csv(w, rows))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::csv_out::serde_header;

    #[test]
    fn the_csv_header_is_the_row_fields() {
        let row = CompareRow { joint: "", force_sq_diff: Exact(0.0), torque_sq_diff: Exact(0.0) };
        assert_eq!(serde_header(row), CompareRow::HEADER);
    }
}
