//! Errors the CLI reports, each with its exit code.

use std::process::ExitCode;

/// A failed command. Bad input (files, flags, values) exits with 2, a diverged simulation with
/// 3, anything else with 1.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The user's input is wrong: a malformed file, a bad value, a missing file.
    #[error("{0}")]
    BadInput(String),
    /// The command could not finish for another reason (an output file could not be written…).
    #[error("{0}")]
    Failed(String),
    /// The simulation diverged (its results were still written); exits with 3.
    #[error("{0}")]
    Diverged(String),
    /// Stopped by Ctrl-C after writing what it had; exits with 130.
    #[error("{0}")]
    Interrupted(String),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            CliError::BadInput(_) => ExitCode::from(2),
            CliError::Failed(_) => ExitCode::from(1),
            CliError::Diverged(_) => ExitCode::from(3),
            CliError::Interrupted(_) => ExitCode::from(130),
        }
    }
}

impl From<mocapsim::bvh::BvhError> for CliError {
    fn from(e: mocapsim::bvh::BvhError) -> Self {
        CliError::BadInput(e.to_string())
    }
}

impl From<mocapsim::output::OutputError> for CliError {
    fn from(e: mocapsim::output::OutputError) -> Self {
        match e {
            mocapsim::output::OutputError::Io { .. } => CliError::Failed(e.to_string()),
            _ => CliError::BadInput(e.to_string()),
        }
    }
}
