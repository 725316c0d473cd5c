//! Number formatting for text outputs: the shortest text that reads back to the same f64.

use serde::{Serialize, Serializer};
use std::fmt;

/// Shortest round-trip text of `v` (`0.1`, `-2.5`, `1e-7`).
pub fn exact(v: f64) -> String {
    Exact(v).to_string()
}

/// A number that displays and serializes as its [`exact`] text: CSV cells hold it, since the
/// csv crate would write `1.0` for 1 where our files have always said `1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact(pub f64);

impl fmt::Display for Exact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut b = ryu::Buffer::new();
        let s = b.format(self.0);
        f.write_str(s.strip_suffix(".0").unwrap_or(s))
    }
}

impl Serialize for Exact {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_text_is_shortest_and_reads_back() {
        for (v, text) in [(1.0, "1"), (-2.5, "-2.5"), (0.1, "0.1"), (1e-7, "1e-7"), (300.0, "300"), (f64::NAN, "NaN")] {
            assert_eq!(exact(v), text);
        }
        for v in [0.016666666666666666, 4.801684264279076e-6, -378.12568966097456] {
            assert_eq!(exact(v).parse::<f64>().map(f64::to_bits), Ok(v.to_bits()), "{v}");
        }
    }
}
