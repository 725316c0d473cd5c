//! Number formatting for text outputs: the shortest text that reads back to the same f64.

/// Shortest round-trip text of `v` (`0.1`, `-2.5`, `1e-7`).
pub fn exact(v: f64) -> String {
    let mut b = ryu::Buffer::new();
    let s = b.format(v);
    s.strip_suffix(".0").unwrap_or(s).to_string()
}
