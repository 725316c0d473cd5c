//! CSV outputs: one serde struct per row, written with the `csv` crate (which quotes a joint
//! name with a comma or a quote in it). Numbers are [`Exact`](super::numbers::Exact) cells.

use serde::Serialize;
use std::io::{self, Write};

/// A row of a CSV output.
pub trait CsvRow: Serialize {
    /// The header line: the row's field names, in order. Written by [`write_csv`] itself, so
    /// that a file without rows still says what its columns are.
    const HEADER: &'static str;
}

/// Writes the header and then one line per row.
pub fn write_csv<R: CsvRow>(w: &mut dyn Write, rows: impl IntoIterator<Item = R>) -> io::Result<()> {
    writeln!(w, "{}", R::HEADER)?;
    let mut out = csv::WriterBuilder::new().has_headers(false).from_writer(w);
    for row in rows {
        out.serialize(row).map_err(io_error)?;
    }
    out.flush()
}

/// The csv crate's error as an I/O error of the same kind, so a closed pipe stays one.
fn io_error(e: csv::Error) -> io::Error {
    let kind = match e.kind() {
        csv::ErrorKind::Io(io) => io.kind(),
        _ => io::ErrorKind::Other,
    };
    io::Error::new(kind, e)
}

/// The header the csv crate derives from `row`'s field names (tests check [`CsvRow::HEADER`]
/// against it).
#[cfg(test)]
pub fn serde_header<R: Serialize>(row: R) -> String {
    let mut out = csv::Writer::from_writer(Vec::new());
    out.serialize(row).expect("serializable");
    let bytes = out.into_inner().expect("in memory");
    String::from_utf8(bytes).expect("UTF-8").lines().next().unwrap_or_default().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::numbers::Exact;

    #[derive(Serialize)]
    struct Row<'a> {
        joint: &'a str,
        value: Exact,
        missing: Option<Exact>,
    }

    impl CsvRow for Row<'_> {
        const HEADER: &'static str = "joint,value,missing";
    }

    #[test]
    fn rows_are_quoted_only_where_csv_needs_it_and_numbers_stay_exact() {
        let rows = [
            Row { joint: "Hips", value: Exact(1.0), missing: None },
            Row { joint: "Left,\"Up\"Leg", value: Exact(0.1), missing: Some(Exact(-2e-7)) },
            Row { joint: "a b", value: Exact(f64::INFINITY), missing: None },
        ];
        let mut out = Vec::new();
        write_csv(&mut out, rows).expect("written");
        let text = String::from_utf8(out).expect("UTF-8");
        assert_eq!(text, "joint,value,missing\nHips,1,\n\"Left,\"\"Up\"\"Leg\",0.1,-2e-7\na b,inf,\n");
        assert_eq!(serde_header(Row { joint: "", value: Exact(0.0), missing: None }), Row::HEADER);
    }

    #[test]
    fn no_rows_is_the_header_alone() {
        let mut out = Vec::new();
        write_csv::<Row>(&mut out, []).expect("written");
        assert_eq!(out, b"joint,value,missing\n");
    }

    #[test]
    fn a_closed_pipe_stays_a_closed_pipe() {
        /// A reader that goes away after the first `left` bytes (`… | head -c`).
        struct Closing {
            left: usize,
        }
        impl Write for Closing {
            fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
                if self.left == 0 {
                    return Err(io::ErrorKind::BrokenPipe.into());
                }
                let n = buf.len().min(self.left);
                self.left -= n;
                Ok(n)
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        // The header goes through; the rows fail inside the csv writer.
        let rows = (0..10_000).map(|i| Row { joint: "Hips", value: Exact(f64::from(i)), missing: None });
        let err = write_csv(&mut Closing { left: 100 }, rows).expect_err("the pipe closed");
        assert_eq!(err.kind(), io::ErrorKind::BrokenPipe);
    }
}
