//! The `mocapsim` command line.

mod cli;

use clap::Parser;
use std::process::ExitCode;

/// Lets a closed pipe (`mocapsim positions f.bvh | head`) end the process quietly, as it does
/// other command-line tools, instead of failing every later write.
#[cfg(unix)]
fn default_sigpipe() {
    // SAFETY: restoring the default disposition of SIGPIPE before any thread is started.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn default_sigpipe() {}

fn main() -> ExitCode {
    default_sigpipe();
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mocapsim: error: {e}");
            e.exit_code()
        }
    }
}
