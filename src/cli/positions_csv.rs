//! The joint-positions CSV layout shared by `positions` and `simulate --positions-out`:
//! `frame,time,joint,x,y,z`, one row per frame and joint, file frame numbers, BVH units.

use super::numbers::exact;
use std::io::{self, Write};

/// The header line.
pub const HEADER: &str = "frame,time,joint,x,y,z";

/// Quotes a CSV field when it needs it.
pub fn csv_field(s: &str) -> std::borrow::Cow<'_, str> {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\"")).into()
    } else {
        s.into()
    }
}

/// Writes the header and one row per (frame, joint).
///
/// `frames` yields `(frame number, time in seconds, positions)` with one position per name.
pub fn write_positions_csv<'a, I>(w: &mut dyn Write, names: &[String], frames: I) -> io::Result<()>
where
    I: IntoIterator<Item = (usize, f64, &'a [[f64; 3]])>,
{
    writeln!(w, "{HEADER}")?;
    let quoted: Vec<_> = names.iter().map(|n| csv_field(n)).collect();
    for (frame, time, positions) in frames {
        let t = exact(time);
        for (name, p) in quoted.iter().zip(positions) {
            writeln!(w, "{frame},{t},{name},{},{},{}", exact(p[0]), exact(p[1]), exact(p[2]))?;
        }
    }
    Ok(())
}
