//! `mocapsim positions`: world positions of every joint per frame.

use super::CliError;
use super::capture_args::CaptureArgs;
use super::positions_csv::write_positions_csv;
use mocapsim::bvh::{Capture, Pose};
use mocapsim::output::{Overwrite, write_file};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `mocapsim positions`.
#[derive(Debug, clap::Args)]
pub struct PositionsArgs {
    #[command(flatten)]
    pub capture: CaptureArgs,
    /// Write to this file instead of standard output (written atomically; an existing file
    /// only with `--force`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing `--out` file.
    #[arg(long)]
    pub force: bool,
    /// JSON instead of CSV.
    #[arg(long)]
    pub json: bool,
    /// Include End Sites (named `<parent>_End` when unnamed).
    #[arg(long)]
    pub end_sites: bool,
}

/// The JSON layout: joint names once, then one entry per frame.
#[derive(Serialize)]
struct PositionsJson<'a> {
    frame_time: f64,
    joints: &'a [String],
    frames: Vec<FrameJson>,
}

#[derive(Serialize)]
struct FrameJson {
    frame: usize,
    time: f64,
    positions: Vec<[f64; 3]>,
}

/// Positions of the chosen entries for every motion frame: `(frame, time, positions)`.
fn frames(capture: &Capture, entries: &[usize]) -> Vec<(usize, f64, Vec<[f64; 3]>)> {
    let kin = capture.kinematics();
    let mut pose = Pose::default();
    capture
        .frames()
        .map(|f| {
            kin.pose_into(f, &mut pose);
            (f, capture.time_of(f), entries.iter().map(|&i| pose.positions[i].to_array()).collect())
        })
        .collect()
}

fn write(args: &PositionsArgs, capture: &Capture, w: &mut dyn Write) -> std::io::Result<()> {
    let sk = &capture.bvh.skeleton;
    let entries: Vec<usize> = (0..sk.len()).filter(|&i| args.end_sites || !sk.joint(i).is_end_site()).collect();
    let names: Vec<String> = entries.iter().map(|&i| sk.display_name(i)).collect();
    let rows = frames(capture, &entries);
    if args.json {
        let doc = PositionsJson {
            frame_time: capture.bvh.motion.frame_time(),
            joints: &names,
            frames: rows.into_iter().map(|(frame, time, positions)| FrameJson { frame, time, positions }).collect(),
        };
        serde_json::to_writer(&mut *w, &doc)?;
        writeln!(w)
    } else {
        write_positions_csv(w, &names, rows.iter().map(|(f, t, p)| (*f, *t, p.as_slice())))
    }
}

/// Runs `mocapsim positions`.
pub fn run(args: PositionsArgs) -> Result<(), CliError> {
    let capture = args.capture.load()?;
    match &args.out {
        Some(path) => write_file(path, Overwrite::if_forced(args.force), &[&args.capture.file], |w| write(&args, &capture, w))?,
        None => {
            let stdout = std::io::stdout();
            let mut lock = std::io::BufWriter::new(stdout.lock());
            match write(&args, &capture, &mut lock).and_then(|()| lock.flush()) {
                Ok(()) => {}
                // A closed pipe (`| head`) is the reader's choice, not an error.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
                Err(e) => return Err(CliError::Failed(format!("standard output: {e}"))),
            }
        }
    }
    Ok(())
}
