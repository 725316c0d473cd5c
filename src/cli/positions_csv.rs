//! The joint-positions CSV layout shared by `positions` and `simulate --positions-out`:
//! `frame,time,joint,x,y,z`, one row per frame and joint, file frame numbers, BVH units.

use super::csv_out::{CsvRow, write_csv};
use super::numbers::Exact;
use serde::Serialize;
use std::io::{self, Write};

/// One joint's position at one frame.
#[derive(Serialize)]
struct PositionRow<'a> {
    frame: usize,
    time: Exact,
    joint: &'a str,
    x: Exact,
    y: Exact,
    z: Exact,
}

impl CsvRow for PositionRow<'_> {
    const HEADER: &'static str = "frame,time,joint,x,y,z";
}

/// Writes the header and one row per (frame, joint).
///
/// `frames` yields `(frame number, time in seconds, positions)` with one position per name.
pub fn write_positions_csv<'a, I>(w: &mut dyn Write, names: &[String], frames: I) -> io::Result<()>
where
    I: IntoIterator<Item = (usize, f64, &'a [[f64; 3]])>,
{
    let rows = frames.into_iter().flat_map(|(frame, time, positions)| {
        names.iter().zip(positions).map(move |(joint, p)| PositionRow {
            frame,
            time: Exact(time),
            joint,
            x: Exact(p[0]),
            y: Exact(p[1]),
            z: Exact(p[2]),
        })
    });
    write_csv(w, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::csv_out::serde_header;

    #[test]
    fn the_header_is_the_row_fields() {
        let row = PositionRow { frame: 0, time: Exact(0.0), joint: "", x: Exact(0.0), y: Exact(0.0), z: Exact(0.0) };
        assert_eq!(serde_header(row), PositionRow::HEADER);
    }

    #[test]
    fn one_row_per_frame_and_joint() {
        let names = vec!["Hips".to_string(), "Left,Leg".to_string()];
        let p = [[0.0, 1.5, -2.0], [1e-7, 2.0, 3.0]];
        let mut out = Vec::new();
        write_positions_csv(&mut out, &names, [(4, 0.5, &p[..])]).expect("written");
        let text = String::from_utf8(out).expect("UTF-8");
        assert_eq!(text, "frame,time,joint,x,y,z\n4,0.5,Hips,0,1.5,-2\n4,0.5,\"Left,Leg\",1e-7,2,3\n");
    }
}
