//! Command-line parsing (clap) and dispatch. Each command's flags are converted into the
//! library's validated configuration types before any work starts.

mod capture_args;
mod compare;
mod csv_out;
mod error;
mod info;
mod numbers;
mod positions;
mod positions_csv;
#[cfg(feature = "viewer")]
mod render;
mod sim_args;
mod simulate;
mod tune;
#[cfg(feature = "viewer")]
mod view;

pub use error::CliError;

/// Replays motion captures inside a physics engine and turns them into new animations.
#[derive(Debug, clap::Parser)]
#[command(name = "mocapsim", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// Show a capture's joints, channels, frames, units, up axis and T-pose frame.
    Info(info::InfoArgs),
    /// Write the world position of every joint per frame (CSV `frame,time,joint,x,y,z` or JSON).
    Positions(positions::PositionsArgs),
    /// Simulate a capture with a body model and controller; print and write its error metrics.
    Simulate(simulate::SimulateArgs),
    /// Tune (Kf, Kvc, n) by the paper's Monte Carlo search (Algorithm 1) or Nelder–Mead.
    Tune(tune::TuneArgs),
    /// Compare the per-body forces and torques of two scenarios on one capture (paper, Table 3).
    Compare(compare::CompareArgs),
    /// Open the desktop viewer: the simulated bodies over the capture's ghost, live settings.
    #[cfg(feature = "viewer")]
    View(view::ViewArgs),
    /// Render stills of chosen frames (ghost and simulation overlaid) to a PNG, without a window.
    #[cfg(feature = "viewer")]
    Render(render::RenderArgs),
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Info(a) => info::run(a),
        Command::Positions(a) => positions::run(a),
        Command::Simulate(a) => simulate::run_simulate(a),
        Command::Tune(a) => tune::run_tune(a),
        Command::Compare(a) => compare::run_compare(a),
        #[cfg(feature = "viewer")]
        Command::View(a) => view::run_view(a),
        #[cfg(feature = "viewer")]
        Command::Render(a) => render::run_render(a),
    }
}
