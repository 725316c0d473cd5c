//! Demo of the viewer with the swinging-chain TEST DOUBLE backend (no simulator).
//!
//! ```text
//! cargo run --example demo
//! cargo run --example demo -- --screenshot-after 5 --screenshot-out shot.png
//! ```

#[path = "../tests/support/chain_backend.rs"]
mod chain_backend;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use chain_backend::{ChainBackend, default_settings};
use mocapsim_output::Overwrite;
use mocapsim_viewer::{ScreenshotRequest, ViewerOptions, run_viewer_with};

const USAGE: &str = "usage: demo [--screenshot-after SECS --screenshot-out PATH]";

fn parse_args() -> Result<Option<ScreenshotRequest>, String> {
    let mut after = None;
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{arg} needs a value\n{USAGE}"));
        match arg.as_str() {
            "--screenshot-after" => {
                let v = value()?;
                let secs: f64 = v.parse().map_err(|_| format!("--screenshot-after: {v:?} is not a number"))?;
                after = Some(Duration::try_from_secs_f64(secs).map_err(|e| format!("--screenshot-after: {e}"))?);
            }
            "--screenshot-out" => out = Some(PathBuf::from(value()?)),
            "-h" | "--help" => return Err(USAGE.into()),
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    match (after, out) {
        (None, None) => Ok(None),
        (Some(after), Some(path)) => Ok(Some(ScreenshotRequest { after, path, overwrite: Overwrite::Allow, inputs: Vec::new() })),
        (None, Some(path)) => Ok(Some(ScreenshotRequest { after: Duration::from_secs(3), path, overwrite: Overwrite::Allow, inputs: Vec::new() })),
        (Some(_), None) => Err(format!("--screenshot-after needs --screenshot-out\n{USAGE}")),
    }
}

fn main() -> ExitCode {
    let screenshot = match parse_args() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    // A short delay per frame makes the progress bar visible.
    let backend = ChainBackend { frames: 150, frame_delay: Duration::from_millis(10) };
    let options = ViewerOptions { title: "mocapsim".into(), screenshot };
    match run_viewer_with(Box::new(backend), default_settings(), options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
