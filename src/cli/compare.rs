//! `mocapsim compare`: how the forces and torques on each body change between two scenarios
//! (the paper's Table 3).

use super::capture_args::CaptureArgs;
use super::numbers::exact;
use super::positions_csv::csv_field;
use super::simulate::{simulate_capture, Simulated};
use super::CliError;
use mocapsim::output::{write_bytes, write_file, Overwrite};
use mocapsim::sim::forces::{compare_runs, JointDiff};
use mocapsim::sim::{LengthUnit, Record, Scenario, SimConfig};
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

/// A scenario's configuration, checked before any capture is read.
fn scenario_config(scenario: &Path) -> Result<SimConfig, CliError> {
    let config = Scenario::load(scenario).map_err(|e| CliError::BadInput(e.to_string()))?;
    config.validate().map_err(|e| CliError::BadInput(format!("{}: {e}", scenario.display())))?;
    Ok(config)
}

fn simulate(args: &CompareArgs, scenario: &Path, config: &SimConfig) -> Result<Simulated, CliError> {
    simulate_capture(&args.capture, config, Record { momenta: true, ..Record::default() }, &format!("{}: ", scenario.display()))
}

/// Runs `mocapsim compare`.
pub fn run_compare(args: CompareArgs) -> Result<(), CliError> {
    let configs = [scenario_config(&args.base)?, scenario_config(&args.other)?];
    let a = simulate(&args, &args.base, &configs[0])?;
    let b = simulate(&args, &args.other, &configs[1])?;
    let dt = a.prepared.frame_time;
    let diffs = compare_runs(&a.out, &b.out, &a.prepared.names, dt).map_err(CliError::BadInput)?;
    let (force_unit, torque_unit) = match a.out.info.length_unit {
        LengthUnit::Metre => ("N".to_string(), "N·m".to_string()),
        LengthUnit::BvhUnit => ("kg·unit/s²".to_string(), "kg·unit²/s²".to_string()),
    };
    let frames = a.out.momenta.len().min(b.out.momenta.len()).saturating_sub(1);
    println!("{} vs {} on {} ({frames} frames; forces in {force_unit}, torques in {torque_unit})", args.base.display(), args.other.display(), args.capture.file.display());
    println!("{:<22} {:>16} {:>16}", "joint", "F̄² diff", "τ̄² diff");
    for d in &diffs {
        println!("{:<22} {:>16.6} {:>16.6}", d.name, d.force_sq_diff, d.torque_sq_diff);
    }
    for (name, run) in [(&args.base, &a.out), (&args.other, &b.out)] {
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
        write_file(path, overwrite, &inputs, |w| {
            writeln!(w, "joint,force_sq_diff,torque_sq_diff")?;
            for d in &diffs {
                writeln!(w, "{},{},{}", csv_field(&d.name), exact(d.force_sq_diff), exact(d.torque_sq_diff))?;
            }
            Ok(())
        })?;
    }
    Ok(())
}
