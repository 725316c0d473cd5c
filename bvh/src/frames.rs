//! The fast path through the motion section: frame lines read straight from the bytes, without
//! tokens or line tracking, in parallel chunks for large captures.
//!
//! It accepts only text the located-error parser in `parse.rs` accepts, and reads the same values
//! bit for bit; anything else (a malformed number, a short or long line, an unusual byte) makes
//! it give up, and the caller re-reads the section with the lexer, which reports the exact error.
//! So errors keep their line, column and order in the file without this module tracking any.

use rayon::prelude::*;

/// Motion text is cut into chunks of about this many bytes, parsed in parallel. Chunk borders do
/// not change the result (each chunk is whole lines), only how the work is shared.
pub(crate) const CHUNK_BYTES: usize = 256 * 1024;

/// The values of every frame line in `text` (row-major) and the number of frames, or `None` when
/// the fast path gives up. `text` is the motion section after the `Frame Time:` value;
/// `expected_values` (usually `Frames:` × channels) only sizes the output and may be wrong.
pub(crate) fn read_frames(text: &[u8], channels: usize, expected_values: usize, chunk_bytes: usize) -> Option<(Vec<f64>, usize)> {
    debug_assert!(channels > 0);
    // Never trust the declared count for sizing: each value needs at least two bytes of text.
    let capacity = expected_values.min(text.len() / 2);
    if text.len() <= chunk_bytes {
        let mut values = Vec::with_capacity(capacity);
        let frames = read_chunk(text, channels, &mut values)?;
        return Some((values, frames));
    }
    let chunks = line_chunks(text, chunk_bytes);
    let parts: Vec<Option<(Vec<f64>, usize)>> = chunks
        .par_iter()
        .map(|chunk| {
            // The chunk's share of the expected values, so a truthful `Frames:` means no regrowth.
            let share = (capacity as u128 * chunk.len() as u128 / text.len() as u128) as usize;
            let mut values = Vec::with_capacity(share + share / 64 + channels);
            read_chunk(chunk, channels, &mut values).map(|frames| (values, frames))
        })
        .collect();
    let mut frames = 0;
    let mut total = 0;
    for part in &parts {
        let (values, n) = part.as_ref()?;
        frames += n;
        total += values.len();
    }
    let mut values = Vec::with_capacity(total);
    for (part, _) in parts.into_iter().flatten() {
        values.extend_from_slice(&part);
    }
    Some((values, frames))
}

/// `text` cut into pieces of about `chunk_bytes`, each ending just after a line break (or at the
/// end), so every piece holds whole lines.
fn line_chunks(text: &[u8], chunk_bytes: usize) -> Vec<&[u8]> {
    let mut chunks = Vec::with_capacity(text.len() / chunk_bytes.max(1) + 1);
    let mut start = 0;
    while start < text.len() {
        let end = line_end_after(text, (start + chunk_bytes.max(1)).min(text.len()));
        chunks.push(&text[start..end]);
        start = end;
    }
    chunks
}

/// The first position at or after `from` that starts a line (or the end of `text`). A `\r\n`
/// pair counts as one break, so no piece starts with the `\n` of a CRLF.
fn line_end_after(text: &[u8], from: usize) -> usize {
    let Some(offset) = text[from..].iter().position(|&b| b == b'\n' || b == b'\r') else {
        return text.len();
    };
    let at = from + offset;
    if text[at] == b'\r' && text.get(at + 1) == Some(&b'\n') { at + 2 } else { at + 1 }
}

/// Reads whole frame lines of exactly `channels` numbers into `out`; returns how many. Blank
/// lines and spaces or tabs around numbers are allowed, as in the lexer; other whitespace bytes
/// (vertical tab, form feed) and braces make it give up.
fn read_chunk(text: &[u8], channels: usize, out: &mut Vec<f64>) -> Option<usize> {
    let mut pos = 0;
    let mut frames = 0;
    loop {
        while text.get(pos).is_some_and(|&b| matches!(b, b' ' | b'\t' | b'\n' | b'\r')) {
            pos += 1;
        }
        if pos == text.len() {
            return Some(frames);
        }
        for _ in 0..channels {
            while text.get(pos).is_some_and(|&b| b == b' ' || b == b'\t') {
                pos += 1;
            }
            let (value, len) = number(&text[pos..])?;
            out.push(value);
            pos += len;
        }
        while text.get(pos).is_some_and(|&b| b == b' ' || b == b'\t') {
            pos += 1;
        }
        if text.get(pos).is_some_and(|&b| b != b'\n' && b != b'\r') {
            return None;
        }
        frames += 1;
    }
}

/// The number at the start of `text` and its length in bytes, when it is a whole token (followed
/// by a space, tab, line break or the end) that `parse::parse_f64` accepts. fast-float2 rounds
/// correctly, as `str::parse::<f64>` does, and reads the same grammar, so the value is the same.
pub(crate) fn number(text: &[u8]) -> Option<(f64, usize)> {
    let first = *text.first()?;
    if !(first.is_ascii_digit() || matches!(first, b'-' | b'+' | b'.')) {
        return None;
    }
    let (value, len) = fast_float2::parse_partial::<f64, _>(text).ok()?;
    let ends_token = text.get(len).is_none_or(|&b| matches!(b, b' ' | b'\t' | b'\n' | b'\r'));
    (ends_token && value.is_finite()).then_some((value, len))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_f64;
    use proptest::prelude::*;

    #[test]
    fn chunks_hold_whole_lines_for_every_line_ending() {
        for text in ["1 2\n3 4\n5 6\n", "1 2\r\n3 4\r\n5 6", "1 2\r3 4\r\r5 6\r", "\n\n1 2 \t\n"] {
            for size in 1..text.len() + 2 {
                let chunks = line_chunks(text.as_bytes(), size);
                assert_eq!(chunks.concat(), text.as_bytes(), "{text:?} in pieces of {size}");
                for c in &chunks[1..] {
                    assert!(!c.starts_with(b"\n") || text.contains("\n\n"), "{text:?}: a piece starts inside a CRLF");
                }
                for c in &chunks[..chunks.len() - 1] {
                    assert!(c.ends_with(b"\n") || c.ends_with(b"\r"), "{text:?}: a piece ends mid-line");
                }
            }
        }
    }

    #[test]
    fn whole_lines_are_read_and_anything_unusual_gives_up() {
        let mut out = Vec::new();
        assert_eq!(read_chunk(b"\r\n 1 -2.5\t+3e1 \r\n\n.5 6. 7\n", 3, &mut out), Some(2));
        assert_eq!(out, [1.0, -2.5, 30.0, 0.5, 6.0, 7.0]);
        for bad in ["1 2\n", "1 2 3 4\n", "1 2 x\n", "1 2 3}\n", "1 2 3\x0b\n", "1 2 nan\n", "1 2 1e999\n", "1 2 1e\n"] {
            assert_eq!(read_chunk(bad.as_bytes(), 3, &mut Vec::new()), None, "{bad:?}");
        }
    }

    proptest! {
        /// The fast number reader takes exactly the tokens `parse_f64` takes, with the same bits.
        #[test]
        fn number_agrees_with_std_on_every_token(token in "[-+.0-9eE]{1,28}|[-+]?[0-9]{0,20}[.]?[0-9]{0,20}([eE][-+]?[0-9]{1,4})?") {
            let std = parse_f64(token.as_bytes());
            for end in ["", " ", "\t", "\r\n", "\n"] {
                let fast = number(format!("{token}{end}").as_bytes());
                let fast = fast.filter(|&(_, len)| len == token.len()).map(|(v, _)| v.to_bits());
                prop_assert_eq!(fast, std.map(f64::to_bits), "{:?}", token);
            }
        }
    }
}
