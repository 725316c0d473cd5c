//! `mocapsim render`: stills of chosen frames, the capture's ghost and the simulated bodies
//! overlaid, one panel per frame side by side, without a window.

use super::CliError;
use super::capture_args::CaptureArgs;
use super::sim_args::SimArgs;
use mocapsim::output::{Overwrite, check_destination};
use mocapsim::viewer::SimBackend;
use mocapsim::viewer::panels::{PanelsError, frame_indices, render_panels};
use mocapsim::viewer::render::{Headless, RenderError, write_png};
use std::path::PathBuf;

/// Arguments of `mocapsim render`. The simulation's own frame range is `--sim-frames` here,
/// since `--frames` names the stills.
#[derive(Debug, clap::Args)]
#[command(mut_arg("frames", |a| a.long("sim-frames").help("Frames to simulate, FIRST:LAST inclusive, as `positions` numbers them [default: all]")))]
pub struct RenderArgs {
    #[command(flatten)]
    pub capture: CaptureArgs,
    /// Frames to draw, comma-separated file frame numbers as `mocapsim positions` numbers
    /// them (e.g. 100,300,500): one panel each, left to right.
    #[arg(long = "frames", id = "stills", value_name = "F1,F2,…", value_delimiter = ',', required = true, num_args = 1..)]
    pub stills: Vec<usize>,
    /// The PNG to write.
    #[arg(long, value_name = "stills.png")]
    pub out: PathBuf,
    /// Size of each panel in pixels.
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = panel_size)]
    pub size: (u32, u32),
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// Parses `WxH` (e.g. `640x480`) into a panel size.
fn panel_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("expected WIDTHxHEIGHT such as 640x480, found {s:?}"))?;
    let n = |t: &str| match t.trim().parse::<u32>() {
        Ok(v) if (1..=8192).contains(&v) => Ok(v),
        _ => Err(format!("expected a size in pixels from 1 to 8192, found {t:?}")),
    };
    Ok((n(w)?, n(h)?))
}

fn panels_error(e: PanelsError) -> CliError {
    match e {
        PanelsError::Diverged { .. } => CliError::Diverged(e.to_string()),
        PanelsError::Render(RenderError::InvalidRequest(_)) => CliError::BadInput(e.to_string()),
        PanelsError::Render(_) => CliError::Failed(e.to_string()),
        PanelsError::NoFrames | PanelsError::OutOfRange { .. } => CliError::BadInput(e.to_string()),
    }
}

/// Runs `mocapsim render`.
pub fn run_render(args: RenderArgs) -> Result<(), CliError> {
    let config = args.sim.config()?;
    let inputs = args.sim.inputs(&args.capture.file);
    let overwrite = Overwrite::if_forced(args.force);
    // Refused before the (slow) run; the file itself is written atomically at the end.
    check_destination(&args.out, overwrite, &inputs)?;
    let backend = SimBackend::load(args.capture.source(), &config).map_err(CliError::BadInput)?;
    // Frames outside the capture are refused before the (slower) run.
    let motion = backend.current().map_err(CliError::Failed)?.prepared.file_frames();
    if let Some(&bad) = args.stills.iter().find(|f| !motion.contains(f)) {
        let last = motion.end.saturating_sub(1);
        return Err(CliError::BadInput(format!(
            "--frames: frame {bad} is not a motion frame of {}; its motion frames are {}..={last}",
            args.capture.file.display(),
            motion.start
        )));
    }
    let playback = backend.playback(&config).map_err(|e| CliError::BadInput(format!("{}{e}", args.sim.source())))?;
    frame_indices(&playback, &args.stills).map_err(panels_error)?;
    let gpu = Headless::open().map_err(|e| CliError::Failed(e.to_string()))?;
    let image = render_panels(&gpu, &playback, &args.stills, args.size).map_err(panels_error)?;
    write_png(&image, &args.out, overwrite, &inputs).map_err(|e| CliError::Failed(e.to_string()))?;
    let (w, h) = image.dimensions();
    println!("{}: {} panel(s), {w}x{h} pixels, frames {} on {}", args.out.display(), args.stills.len(), join(&args.stills), gpu.adapter_name);
    Ok(())
}

fn join(frames: &[usize]) -> String {
    frames.iter().map(usize::to_string).collect::<Vec<_>>().join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_are_refused() {
        assert_eq!(panel_size("640x480"), Ok((640, 480)));
        assert_eq!(panel_size("32X16"), Ok((32, 16)));
        for bad in ["640", "0x10", "10x", "ax3", "9000x10"] {
            assert!(panel_size(bad).is_err(), "{bad} accepted");
        }
    }
}
