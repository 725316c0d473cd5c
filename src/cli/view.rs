//! `mocapsim view`: the desktop viewer on a capture, with live settings.

use super::CliError;
use super::capture_args::CaptureArgs;
use super::sim_args::SimArgs;
use mocapsim::output::Overwrite;
use mocapsim::output::check_destination;
use mocapsim::viewer::{ScreenshotRequest, SimBackend, ViewerOptions, run_viewer_with};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Arguments of `mocapsim view`.
#[derive(Debug, clap::Args)]
pub struct ViewArgs {
    #[command(flatten)]
    pub capture: CaptureArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    /// For scripts: seconds after the window opens (and the first run is shown) to save a
    /// screenshot to --screenshot-out and quit.
    #[arg(long, value_name = "SECS", hide = true, requires = "screenshot_out")]
    pub screenshot_after: Option<f64>,
    /// For scripts: the screenshot PNG to write (after 3 s unless --screenshot-after says).
    #[arg(long, value_name = "PATH", hide = true)]
    pub screenshot_out: Option<PathBuf>,
    /// Replace an existing screenshot file.
    #[arg(long, hide = true)]
    pub force: bool,
}

fn screenshot(args: &ViewArgs) -> Result<Option<ScreenshotRequest>, CliError> {
    let Some(path) = &args.screenshot_out else { return Ok(None) };
    let secs = args.screenshot_after.unwrap_or(3.0);
    let after = Duration::try_from_secs_f64(secs).map_err(|e| CliError::BadInput(format!("--screenshot-after {secs}: {e}")))?;
    let inputs = args.sim.inputs(&args.capture.file);
    let overwrite = Overwrite::if_forced(args.force);
    // Refused before the window opens; the file itself is written atomically later.
    check_destination(path, overwrite, &inputs)?;
    let inputs = inputs.into_iter().map(Path::to_path_buf).collect();
    Ok(Some(ScreenshotRequest { after, path: path.clone(), overwrite, inputs }))
}

/// Runs `mocapsim view`.
pub fn run_view(args: ViewArgs) -> Result<(), CliError> {
    let config = args.sim.config()?;
    let screenshot = screenshot(&args)?;
    let backend = SimBackend::load(args.capture.source(), &config).map_err(CliError::BadInput)?;
    let name = args.capture.file.file_name().map_or_else(|| args.capture.file.display().to_string(), |n| n.to_string_lossy().into_owned());
    let options = ViewerOptions { title: format!("mocapsim — {name}"), screenshot };
    run_viewer_with(Box::new(backend), config, options).map_err(CliError::Failed)
}
