//! `mocapsim simulate`: a capture in, a simulated copy out, with its error metrics.

use super::CliError;
use super::capture_args::CaptureArgs;
use super::csv_out::{CsvRow, write_csv};
use super::numbers::{Exact, exact};
use super::positions_csv::write_positions_csv;
use super::sim_args::SimArgs;
use mocapsim::output::{Overwrite, write_bytes, write_file};
use mocapsim::plot::{LinePlot, Series};
use mocapsim::sim::export::{ExportJoints, simulated_bvh_with};
use mocapsim::sim::{ControllerKind, FloorSource, MetricsDoc, PreparedCapture, Record, RunOutput, SimConfig, SimulatedRun};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// How an export writes joints off a rigid rig, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportJointsArg {
    /// Translation channels where a joint left its rig: within 0.5 mm of the run.
    Exact,
    /// The rig's constant translations kept, rotations only (below the root).
    Rigid,
}

impl From<ExportJointsArg> for ExportJoints {
    fn from(a: ExportJointsArg) -> Self {
        match a {
            ExportJointsArg::Exact => ExportJoints::Exact,
            ExportJointsArg::Rigid => ExportJoints::Rigid,
        }
    }
}

/// Arguments of `mocapsim simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub capture: CaptureArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Write the metrics as JSON (keys documented in the README).
    #[arg(long, value_name = "out.json")]
    pub metrics: Option<PathBuf>,
    /// Write the per-frame, per-joint error as CSV `frame,time,joint,sq_err,err_mm,torque_nm,grf_n,external_force_n`.
    #[arg(long, value_name = "errors.csv")]
    pub trace: Option<PathBuf>,
    /// Plot squared error against frame (the paper's Fig. 2) as PNG.
    #[arg(long, value_name = "errors.png")]
    pub plot: Option<PathBuf>,
    /// Joints drawn in the plot besides the mean over joints [default: the root and the worst joint].
    #[arg(long = "plot-joint", value_name = "JOINT")]
    pub plot_joints: Vec<String>,
    /// Write the simulated motion: BVH (the original hierarchy, offsets, channel order and
    /// frame time; frames numbered like the original), or glTF 2.0 for a `.glb` or `.gltf`
    /// name (a node per joint, one animation, a capsule per bone; metres, +Y up).
    #[arg(long, value_name = "result.bvh")]
    pub out: Option<PathBuf>,
    /// How `--out` writes a joint the run moved off a rigid rig (a link that opened, a body
    /// that left its bone): `exact` gives it a zero OFFSET and translation channels, so every
    /// joint is within 0.5 mm of the run; `rigid` keeps the rig's constant translations and
    /// writes rotations only below the root (and floating joints).
    #[arg(long, value_enum, default_value = "exact", value_name = "HOW", requires = "out")]
    pub export_joints: ExportJointsArg,
    /// Write the simulated joint positions per frame, in the layout of `mocapsim positions`.
    #[arg(long, value_name = "sim.csv")]
    pub positions_out: Option<PathBuf>,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
    /// Print the metrics JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Loads, prepares and simulates a capture for a configuration. `source` prefixes
/// configuration errors (the scenario file).
pub fn simulate_capture(capture: &CaptureArgs, config: &SimConfig, record: Record, source: &str) -> Result<SimulatedRun, CliError> {
    let loaded = Arc::new(capture.source().load(config)?);
    loaded.simulate(config, record, &|_| {}).map_err(|e| CliError::BadInput(format!("{source}{e}")))
}

fn print_table(out: &RunOutput, file: &Path) {
    let i = &out.info;
    let m = &out.metrics;
    println!(
        "{}: {} model, {} controller (kf {}, kvc {}, n {}{})",
        file.display(),
        i.model.name(),
        i.controller.name(),
        exact(i.kf),
        exact(i.kvc),
        i.order,
        if i.controller != ControllerKind::Paper { format!(", kp {}", exact(i.kp)) } else { String::new() }
    );
    println!(
        "  {} bodies, {} links ({} fixed); joints without a body of their own: {}",
        i.bodies,
        i.links,
        i.fixed_links,
        if i.merged_joints.is_empty() { "none".to_string() } else { i.merged_joints.join(", ") }
    );
    if let Some(mover) = &i.mover_root {
        println!("  {mover} is a ground-level mover root: no body, no part in the floor fit; {} is the figure's root", i.root_joint);
    }
    let ground = match (i.floor, i.ground_plane, i.floor_fit) {
        (Some(f), Some(g), Some(fit)) => {
            let how = match fit {
                FloorSource::Stance => "fitted through the feet's stance points",
                FloorSource::Given => "as given",
                FloorSource::Lowest => "lowest joint",
            };
            format!(
                "floor at {} = {:.4} units under the start ({how}, tilt {:.2}°), ground plane {:.4} units",
                i.up.label(),
                f,
                i.floor_tilt_deg.unwrap_or(0.0),
                g
            )
        }
        _ => "no ground".to_string(),
    };
    let gravity_unit = if i.unit_scale == 1.0 { "units/s²" } else { "m/s²" };
    println!("  {} m per unit, up {}, gravity {} {gravity_unit}, {ground}", exact(i.unit_scale), i.up.label(), exact(i.gravity));
    println!("  frames {}..={} ({} measured), substeps {} (mean {:.2})", i.frame_range[0], i.frame_range[1], m.frames, i.substeps, i.mean_substeps);
    if let Some(residual) = i.residual {
        println!(
            "  torque: body mass {:.1} kg, residual {}, target smoothing {} s",
            i.body_mass,
            if residual { "on" } else { "off" },
            exact(i.target_smoothing.unwrap_or(0.0))
        );
    }
    println!();
    let torques = m.joints.iter().any(|j| j.torque_rms_nm.is_some());
    if torques {
        println!("{:<22} {:>14} {:>14} {:>10} {:>10} {:>10}", "joint", "mean e² (u²)", "var (u⁴)", "mean mm", "rms N·m", "peak N·m");
    } else {
        println!("{:<22} {:>14} {:>14} {:>10}", "joint", "mean e² (u²)", "var (u⁴)", "mean mm");
    }
    for j in &m.joints {
        match (torques, j.torque_rms_nm, j.torque_peak_nm) {
            (true, Some(rms), Some(peak)) => {
                println!("{:<22} {:>14.6} {:>14.6} {:>10.2} {:>10.2} {:>10.2}", j.name, j.mean_sq_err, j.var, j.mpjpe_mm, rms, peak)
            }
            (true, _, _) => println!("{:<22} {:>14.6} {:>14.6} {:>10.2} {:>10} {:>10}", j.name, j.mean_sq_err, j.var, j.mpjpe_mm, "-", "-"),
            _ => println!("{:<22} {:>14.6} {:>14.6} {:>10.2}", j.name, j.mean_sq_err, j.var, j.mpjpe_mm),
        }
    }
    println!();
    println!("mean squared error ē²ρ  {:.6} BVH units²   (σ²ρ {:.6})", m.mean_sq_err, m.var);
    println!("mean position error     {:.3} mm", m.mpjpe_mm);
    if let Some(w) = &m.worst {
        println!("worst                   {} at frame {} ({:.6} units²)", w.joint, w.frame, w.sq_err);
    }
    println!(
        "growth                  {:+.3e} units²/s (first third {:.6}, last third {:.6})",
        m.growth.slope_per_s, m.growth.first_third, m.growth.last_third
    );
    if let Some(g) = m.max_joint_gap_mm {
        println!("max joint gap           {g:.3} mm");
    }
    if !m.cuts.is_empty() {
        let frames: Vec<String> = m.cuts.iter().map(usize::to_string).collect();
        println!("cuts                    frames {} (bodies put back on the target there; left out of the gap)", frames.join(", "));
    }
    let w = &m.external_wrench;
    println!(
        "external wrench         force {:.1} % of weight (max {:.1}), torque {:.2} % of weight × height (max {:.2})",
        w.force_mean_pct_weight, w.force_max_pct_weight, w.torque_mean_pct, w.torque_max_pct
    );
    println!("ground carried          {:.1} % of weight on average (max {:.1} %)", m.contact.mean_pct_weight, m.contact.max_pct_weight);
    if let Some(p) = &m.plausibility {
        for (label, s) in [("(sim)    ", &p.sim), ("(capture)", &p.capture)] {
            println!(
                "plausibility {label}  penetration {:.2} mm ({} frames, deepest {:.1} mm), float {:.2} mm, skate {:.2} mm",
                s.penetration_mm, s.penetration_frames, s.penetration_max_mm, s.float_mm, s.skate_mm
            );
        }
    }
    let limited: Vec<String> =
        m.joints.iter().filter(|j| j.torque_limited_frames > 0).map(|j| format!("{} ({} frames)", j.name, j.torque_limited_frames)).collect();
    if !limited.is_empty() {
        println!("torque limit hit        {}", limited.join(", "));
    }
    if let Some(f) = m.fell_at_frame {
        println!("FELL at frame {f}: the root was more than 0.5 m from its target; the run stopped there");
    }
    match m.diverged_at_frame {
        Some(f) => println!("DIVERGED at frame {f}: the bodies flew apart; metrics cover the frames before it"),
        None => println!("diverged                no"),
    }
    println!("wall time               {:.3} s", m.wall_seconds);
}

/// One row of `--trace`: one joint at one frame (the columns the README documents).
#[derive(Serialize)]
struct TraceRow<'a> {
    frame: usize,
    time: Exact,
    joint: &'a str,
    sq_err: Exact,
    err_mm: Exact,
    torque_nm: Exact,
    grf_n: Exact,
    external_force_n: Exact,
}

impl CsvRow for TraceRow<'_> {
    const HEADER: &'static str = "frame,time,joint,sq_err,err_mm,torque_nm,grf_n,external_force_n";
}

fn write_trace(path: &Path, out: &RunOutput, prepared: &PreparedCapture, overwrite: Overwrite, inputs: &[&Path]) -> Result<(), CliError> {
    let mm = out.info.metres_per_unit * 1000.0;
    let rows = out.trace.iter().enumerate().flat_map(|(k, row)| {
        let frame = out.frames[k + 1];
        let physics = out.physics.get(k);
        let grf = physics.map_or(0.0, |p| p.ground_force.length());
        let ext = physics.map_or(0.0, |p| p.external_force.length());
        prepared.names.iter().zip(row).enumerate().map(move |(j, (joint, &e2))| TraceRow {
            frame,
            time: Exact(frame as f64 * prepared.frame_time),
            joint,
            sq_err: Exact(f64::from(e2)),
            err_mm: Exact(f64::from(e2).sqrt() * mm),
            torque_nm: Exact(physics.and_then(|p| p.joint_torques.get(j)).copied().unwrap_or(0.0)),
            grf_n: Exact(grf),
            external_force_n: Exact(ext),
        })
    });
    write_file(path, overwrite, inputs, |w| write_csv(w, rows))?;
    Ok(())
}

/// The error plot: the mean over joints and a few joints against frame.
fn error_plot(out: &RunOutput, prepared: &PreparedCapture, joints: &[String], file: &Path) -> Result<LinePlot, CliError> {
    let frames = &out.frames[1..];
    let mean: Vec<(f64, f64)> =
        frames.iter().zip(&out.trace).map(|(&f, row)| (f as f64, row.iter().map(|&e| f64::from(e)).sum::<f64>() / row.len().max(1) as f64)).collect();
    let mut picks: Vec<usize> = Vec::new();
    for name in joints {
        let j = prepared
            .find(name)
            .ok_or_else(|| CliError::BadInput(format!("--plot-joint: unknown joint `{name}`; valid joint names: {}", prepared.names.join(", "))))?;
        picks.push(j);
    }
    if joints.is_empty() {
        // The figure's root (a ground-level mover root stands apart from it).
        let root = prepared.find(&out.info.root_joint).unwrap_or(0);
        picks.push(root);
        if let Some(w) = out.metrics.worst.as_ref().and_then(|w| prepared.find(&w.joint))
            && w != root
        {
            picks.push(w);
        }
    }
    let mut series = vec![Series::new("mean over joints", mean)];
    for j in picks {
        series.push(Series::new(prepared.names[j].clone(), frames.iter().zip(&out.trace).map(|(&f, row)| (f as f64, f64::from(row[j]))).collect()));
    }
    let name = file.file_name().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned());
    Ok(LinePlot {
        title: format!("Squared error against frame: {name} ({}, {})", out.info.model.name(), out.info.controller.name()),
        x_label: "frame".into(),
        y_label: "squared error (BVH units²)".into(),
        series,
        log_y: false,
    })
}

/// What `--out` writes, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum OutFormat {
    /// BVH (any extension but the glTF ones).
    Bvh,
    /// Binary glTF (`.glb`).
    Glb,
    /// glTF JSON with the buffer embedded (`.gltf`).
    Gltf,
}

impl OutFormat {
    fn of(path: &Path) -> OutFormat {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("glb") => OutFormat::Glb,
            Some("gltf") => OutFormat::Gltf,
            _ => OutFormat::Bvh,
        }
    }
}

/// The simulated motion as glTF: metres, +Y up, the simulated frames only (a T-pose frame the
/// BVH export keeps for its numbering is left out).
fn gltf_export(
    bvh: &mocapsim::bvh::Bvh,
    prepared: &PreparedCapture,
    out: &RunOutput,
    config: &SimConfig,
    format: OutFormat,
) -> Result<Vec<u8>, mocapsim::gltf::GltfError> {
    let kin = mocapsim::bvh::Kinematics::new(bvh, config.position_channels);
    let total = bvh.motion.frame_count();
    let first = total.saturating_sub(out.frames.len());
    let opts = mocapsim::gltf::GltfOptions {
        metres_per_unit: out.info.metres_per_unit,
        up: config.up.unwrap_or(prepared.up_guess),
        body_radius_m: (mocapsim::sim::setup::BODY_RADIUS_FRACTION * prepared.figure_height() * out.info.metres_per_unit) as f32,
        frames: Some(first..total),
    };
    let doc = mocapsim::gltf::gltf_from_bvh(&kin, &opts)?;
    Ok(match format {
        OutFormat::Gltf => doc.to_gltf_json().into_bytes(),
        _ => doc.to_glb(),
    })
}

/// Runs `mocapsim simulate`.
pub fn run_simulate(args: SimulateArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let config = args.sim.config()?;
    let record =
        Record { trace: args.trace.is_some() || args.plot.is_some(), poses: args.positions_out.is_some() || args.out.is_some(), momenta: false };
    let overwrite = Overwrite::if_forced(args.force);
    let file = args.capture.file.clone();
    let inputs = args.sim.inputs(&file);
    let mut run = simulate_capture(&args.capture, &config, record, &args.sim.source())?;
    run.output.metrics.wall_seconds = started.elapsed().as_secs_f64();
    let (out, capture, prepared) = (&run.output, &run.loaded.capture, &run.loaded.prepared);
    if let Some(path) = &args.trace {
        write_trace(path, out, prepared, overwrite, &inputs)?;
    }
    if let Some(path) = &args.plot {
        let plot = error_plot(out, prepared, &args.plot_joints, &file)?;
        let png = plot.to_png(1200, 600).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
        write_bytes(path, overwrite, &inputs, &png)?;
    }
    if let Some(path) = &args.positions_out {
        let rows: Vec<Vec<[f64; 3]>> = out.positions.iter().map(|f| f.iter().map(|p| p.to_array()).collect()).collect();
        let frames = out.frames.iter().zip(&rows).map(|(&f, p)| (f, f as f64 * prepared.frame_time, p.as_slice()));
        write_file(path, overwrite, &inputs, |w| write_positions_csv(w, &prepared.names, frames))?;
    }
    if let Some(path) = &args.out {
        let bvh = simulated_bvh_with(capture, prepared, out, args.export_joints.into())
            .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
        match OutFormat::of(path) {
            OutFormat::Bvh => write_file(path, overwrite, &inputs, |w| mocapsim::bvh::write_bvh(&bvh, w))?,
            format => {
                let bytes = gltf_export(&bvh, prepared, out, &config, format).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
                write_bytes(path, overwrite, &inputs, &bytes)?;
            }
        }
    }
    for f in &out.metrics.cuts {
        eprintln!(
            "warning: {}: frame {f} is a cut (joints jump far beyond the capture's own motion); the bodies were put back on the target there",
            file.display()
        );
    }
    let doc = MetricsDoc::new(out, file.display().to_string());
    if let Some(path) = &args.metrics {
        let text = doc.to_json_pretty().map_err(|e| CliError::Failed(e.to_string()))?;
        write_bytes(path, overwrite, &inputs, format!("{text}\n").as_bytes())?;
    }
    if args.json {
        println!("{}", doc.to_json_pretty().map_err(|e| CliError::Failed(e.to_string()))?);
    } else {
        print_table(out, &file);
    }
    match out.metrics.diverged_at_frame {
        Some(f) => Err(CliError::Diverged(format!("the simulation diverged at frame {f}"))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::csv_out::serde_header;

    #[test]
    fn the_trace_header_is_the_row_fields() {
        let e = Exact(0.0);
        let row = TraceRow { frame: 0, time: e, joint: "", sq_err: e, err_mm: e, torque_nm: e, grf_n: e, external_force_n: e };
        assert_eq!(serde_header(row), TraceRow::HEADER);
    }
}
