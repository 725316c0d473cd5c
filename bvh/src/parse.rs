//! The BVH parser: hierarchy, then motion, with every error located at a line and column.
//!
//! Accepts what real exporters write: any channel order and count (0–6) on any joint, channel
//! names and keywords in any case, several `ROOT`s, `End Site` with or without a name, names
//! glued to braces (`ROOT Hips{`), CRLF/LF/CR line endings, tabs, a UTF-8 byte-order mark, no
//! trailing newline, `Frame Time:0.03` without a space, and scientific notation. The declared
//! `Frames:` count is checked against the data but never used to size an allocation.
//!
//! The frame lines take the fast path in `frames.rs` (bytes straight to numbers, large captures in
//! parallel chunks); when it gives up, the lexer reads them again here and names the first error.

use crate::Bvh;
use crate::channel::Channel;
use crate::error::ParseError;
use crate::frames;
use crate::lexer::{Lexer, Token};
use crate::motion::Motion;
use crate::skeleton::{Joint, JointKind, Skeleton};
use glam::DVec3;

/// How to treat a `Frames:` count that disagrees with the motion lines that follow.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum FrameCount {
    /// A count that differs from the data is an error (the default).
    #[default]
    Strict,
    /// Keep every complete frame the file holds, whatever `Frames:` says.
    FromData,
}

/// Options for [`parse`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ParseOptions {
    /// What to do when `Frames:` disagrees with the data.
    pub frame_count: FrameCount,
}

/// The most channels one joint may declare (three positions and three rotations).
pub const MAX_CHANNELS_PER_JOINT: usize = 6;

/// The deepest nesting of joints accepted. Real skeletons are under 64 levels deep (a 170-joint
/// DAZ rig is 20); the limit keeps a hostile file from exhausting the stack.
pub const MAX_DEPTH: usize = 256;

/// Parses BVH text. `source_name` is used in error messages (usually the file path).
///
/// ```
/// let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n \
///             End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n10 20 30\n";
/// let bvh = mocapsim_bvh::parse(text.as_bytes(), "inline.bvh", Default::default()).unwrap();
/// assert_eq!(bvh.motion.frame_count(), 1);
/// let err = mocapsim_bvh::parse(b"HIERARCHY\nJOINT x", "bad.bvh", Default::default()).unwrap_err();
/// assert_eq!(err.to_string(), "bad.bvh:2:1: expected ROOT, found `JOINT`");
/// ```
pub fn parse(text: &[u8], source_name: &str, options: ParseOptions) -> Result<Bvh, ParseError> {
    parse_with(text, source_name, options, FrameReader::Fast)
}

/// How the frame lines are read: both give the same result, the lexer alone is the reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FrameReader {
    /// `frames::read_frames`, falling back to the lexer when it gives up.
    Fast,
    /// The lexer only (what the fast path is checked against).
    #[cfg_attr(not(test), allow(dead_code))]
    Lexer,
}

fn parse_with(text: &[u8], source_name: &str, options: ParseOptions, reader: FrameReader) -> Result<Bvh, ParseError> {
    let text = text.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(text);
    let mut parser = Parser { lx: Lexer::new(text), source: source_name, joints: Vec::new(), next_column: 0 };
    let skeleton = parser.hierarchy()?;
    let motion = parser.motion(skeleton.channel_count(), options, reader)?;
    Ok(Bvh { skeleton, motion })
}

struct Parser<'a, 's> {
    lx: Lexer<'a>,
    source: &'s str,
    joints: Vec<Joint>,
    next_column: usize,
}

/// How a token is shown in an error message.
fn describe(token: Option<&Token<'_>>, at_end: &str) -> String {
    match token {
        None => at_end.to_string(),
        Some(t) => {
            let s = t.as_str();
            let shown: String = s.chars().take(40).collect();
            if shown.len() < s.len() { format!("`{shown}…`") } else { format!("`{shown}`") }
        }
    }
}

impl<'a> Parser<'a, '_> {
    fn error_at(&self, line: usize, column: usize, expected: impl Into<String>, found: impl Into<String>) -> ParseError {
        ParseError { source_name: self.source.to_string(), line, column, expected: expected.into(), found: found.into() }
    }

    /// An error at `token`, or at the cursor when there is none.
    fn error(&self, token: Option<&Token<'_>>, expected: impl Into<String>) -> ParseError {
        let (line, column) = token.map_or((self.lx.line(), self.lx.column()), |t| (t.line, t.column));
        self.error_at(line, column, expected, describe(token, "end of file"))
    }

    fn next(&mut self) -> Option<Token<'a>> {
        self.lx.next_token()
    }

    fn expect_keyword(&mut self, keyword: &str) -> Result<Token<'a>, ParseError> {
        match self.next() {
            Some(t) if t.is(keyword) => Ok(t),
            other => Err(self.error(other.as_ref(), keyword)),
        }
    }

    fn number(&self, token: Option<Token<'_>>, what: &str) -> Result<f64, ParseError> {
        let t = token.ok_or_else(|| self.error(None, what))?;
        parse_f64(t.text).ok_or_else(|| self.error(Some(&t), what))
    }

    fn hierarchy(&mut self) -> Result<Skeleton, ParseError> {
        self.expect_keyword("HIERARCHY")?;
        let first = self.next();
        match first {
            Some(t) if t.is("ROOT") => self.joint(JointKind::Root, None, 0)?,
            other => return Err(self.error(other.as_ref(), "ROOT")),
        }
        loop {
            match self.next() {
                Some(t) if t.is("ROOT") => self.joint(JointKind::Root, None, 0)?,
                Some(t) if t.is("MOTION") => break,
                other => return Err(self.error(other.as_ref(), "ROOT or MOTION")),
            }
        }
        let joints = std::mem::take(&mut self.joints);
        Skeleton::new(joints).map_err(|msg| self.error_at(self.lx.line(), self.lx.column(), "a consistent hierarchy", msg))
    }

    /// The name tokens on the rest of the current line, up to an opening brace.
    fn name_on_line(&mut self) -> String {
        let mut parts: Vec<String> = Vec::new();
        loop {
            let mut probe = self.lx.clone();
            match probe.next_on_line() {
                Some(t) if t.text != b"{" => {
                    parts.push(t.as_str().into_owned());
                    self.lx = probe;
                }
                _ => break,
            }
        }
        parts.join(" ")
    }

    fn open_brace(&mut self) -> Result<(), ParseError> {
        match self.next() {
            Some(t) if t.text == b"{" => Ok(()),
            other => Err(self.error(other.as_ref(), "`{`")),
        }
    }

    fn offset(&mut self) -> Result<DVec3, ParseError> {
        let mut v = [0.0; 3];
        for (k, slot) in v.iter_mut().enumerate() {
            let t = self.next();
            // The message is only formatted for an error: no allocation per value.
            *slot = t.and_then(|t| parse_f64(t.text)).ok_or_else(|| self.error(t.as_ref(), format!("OFFSET value {} of 3 (a number)", k + 1)))?;
        }
        Ok(DVec3::from_array(v))
    }

    fn channels(&mut self) -> Result<Vec<Channel>, ParseError> {
        let count_token = self.next();
        let count = count_token
            .and_then(|t| std::str::from_utf8(t.text).ok()?.parse::<usize>().ok())
            .filter(|&n| n <= MAX_CHANNELS_PER_JOINT)
            .ok_or_else(|| self.error(count_token.as_ref(), "a channel count from 0 to 6"))?;
        let mut channels: Vec<Channel> = Vec::with_capacity(count);
        for k in 0..count {
            let t = self.next();
            let channel = t
                .and_then(|t| std::str::from_utf8(t.text).ok()?.parse::<Channel>().ok())
                .ok_or_else(|| self.error(t.as_ref(), format!("channel {} of {count} (Xposition … Zrotation)", k + 1)))?;
            if channels.contains(&channel) {
                return Err(self.error(t.as_ref(), format!("a channel not already listed for this joint ({channel} is repeated)")));
            }
            channels.push(channel);
        }
        Ok(channels)
    }

    /// Parses a ROOT or JOINT block at nesting `depth`; the keyword is already consumed.
    fn joint(&mut self, kind: JointKind, parent: Option<usize>, depth: usize) -> Result<(), ParseError> {
        if depth >= MAX_DEPTH {
            let t = self.lx.peek_token();
            return Err(self.error(t.as_ref(), format!("at most {MAX_DEPTH} levels of nested joints")));
        }
        let name_line = self.lx.line();
        let name_column = self.lx.column();
        let name = self.name_on_line();
        if name.is_empty() {
            let found = self.lx.clone().next_on_line();
            return Err(self.error_at(name_line, name_column, "a joint name", describe(found.as_ref(), "end of line")));
        }
        self.open_brace()?;
        let index = self.joints.len();
        self.joints.push(Joint { name, kind, parent, offset: DVec3::ZERO, channels: Vec::new(), first_channel: self.next_column });
        let mut have_offset = false;
        let mut have_channels = false;
        let mut have_children = false;
        loop {
            let t = self.next();
            match t {
                Some(t) if t.is("OFFSET") => {
                    if have_offset {
                        return Err(self.error(Some(&t), "one OFFSET per joint"));
                    }
                    self.joints[index].offset = self.offset()?;
                    have_offset = true;
                }
                Some(t) if t.is("CHANNELS") => {
                    if have_channels {
                        return Err(self.error(Some(&t), "one CHANNELS line per joint"));
                    }
                    if have_children {
                        return Err(self.error(Some(&t), "CHANNELS before the joint's children"));
                    }
                    let channels = self.channels()?;
                    self.joints[index].first_channel = self.next_column;
                    self.next_column += channels.len();
                    self.joints[index].channels = channels;
                    have_channels = true;
                }
                Some(t) if t.is("JOINT") => {
                    if !have_channels {
                        // A joint without CHANNELS is a joint without motion data: its columns are empty.
                        self.joints[index].first_channel = self.next_column;
                        have_channels = true;
                    }
                    have_children = true;
                    self.joint(JointKind::Joint, Some(index), depth + 1)?;
                }
                Some(t) if t.is("End") => {
                    match self.next() {
                        Some(s) if s.is("Site") => {}
                        other => return Err(self.error(other.as_ref(), "`Site` after `End`")),
                    }
                    if !have_channels {
                        self.joints[index].first_channel = self.next_column;
                        have_channels = true;
                    }
                    have_children = true;
                    self.end_site(index)?;
                }
                Some(t) if t.text == b"}" => {
                    if !have_offset {
                        return Err(self.error(Some(&t), format!("OFFSET in joint `{}`", self.joints[index].name)));
                    }
                    if !have_channels {
                        self.joints[index].first_channel = self.next_column;
                    }
                    return Ok(());
                }
                other => return Err(self.error(other.as_ref(), "OFFSET, CHANNELS, JOINT, End Site or `}`")),
            }
        }
    }

    /// Parses an End Site block; `End Site` is already consumed.
    fn end_site(&mut self, parent: usize) -> Result<(), ParseError> {
        let name = self.name_on_line();
        self.open_brace()?;
        self.expect_keyword("OFFSET")?;
        let offset = self.offset()?;
        match self.next() {
            Some(t) if t.text == b"}" => {}
            other => return Err(self.error(other.as_ref(), "`}` closing the End Site")),
        }
        self.joints.push(Joint {
            name,
            kind: JointKind::EndSite,
            parent: Some(parent),
            offset,
            channels: Vec::new(),
            first_channel: self.next_column,
        });
        Ok(())
    }

    /// Reads `Key:` followed by a value, accepting `Key:value` glued together.
    fn keyed_value(&mut self, key: &str) -> Result<Token<'a>, ParseError> {
        let t = self.next();
        let Some(t) = t.filter(|t| t.text.len() >= key.len() && t.text[..key.len()].eq_ignore_ascii_case(key.as_bytes())) else {
            return Err(self.error(t.as_ref(), format!("`{key}`")));
        };
        if t.text.len() > key.len() {
            let rest = &t.text[key.len()..];
            return Ok(Token { text: rest, line: t.line, column: t.column + key.len() });
        }
        self.next().ok_or_else(|| self.error(None, format!("a value after `{key}`")))
    }

    fn motion(&mut self, channels: usize, options: ParseOptions, reader: FrameReader) -> Result<Motion, ParseError> {
        let frames_token = self.keyed_value("Frames:")?;
        let declared = std::str::from_utf8(frames_token.text)
            .ok()
            .and_then(|s| s.parse::<u64>().ok())
            .ok_or_else(|| self.error(Some(&frames_token), "a whole number of frames after `Frames:`"))?;
        let frames_line = frames_token.line;
        match self.next() {
            Some(t) if t.is("Frame") => {}
            other => return Err(self.error(other.as_ref(), "`Frame Time:`")),
        }
        let time_token = self.keyed_value("Time:")?;
        let frame_time =
            parse_f64(time_token.text).filter(|&t| t > 0.0).ok_or_else(|| self.error(Some(&time_token), "a positive frame time in seconds"))?;
        if let Some(extra) = self.lx.next_on_line() {
            return Err(self.error(Some(&extra), "end of line after the frame time"));
        }
        if channels == 0 {
            return self.motion_without_channels(declared, frame_time);
        }
        let declared_values = usize::try_from(declared).unwrap_or(usize::MAX).saturating_mul(channels);
        if reader == FrameReader::Fast
            && let Some((values, frames)) = frames::read_frames(self.lx.rest(), channels, declared_values, frames::CHUNK_BYTES)
            && (frames as u64 == declared || options.frame_count == FrameCount::FromData)
        {
            return Ok(Motion::new(frame_time, channels, values).expect("every frame read has exactly `channels` values"));
        }
        self.frames_with_lexer(channels, declared, frames_line, frame_time, options)
    }

    /// Reads the frame lines token by token, naming the first error's line and column.
    fn frames_with_lexer(
        &mut self,
        channels: usize,
        declared: u64,
        frames_line: usize,
        frame_time: f64,
        options: ParseOptions,
    ) -> Result<Motion, ParseError> {
        // Never trust `Frames:` for sizing: each value needs at least two bytes of text.
        let by_size = self.lx.remaining() / 2;
        let capacity = usize::try_from(declared).unwrap_or(usize::MAX).saturating_mul(channels).min(by_size);
        let mut values = Vec::with_capacity(capacity);
        let mut frames: u64 = 0;
        while self.lx.skip_empty_lines() {
            if frames == declared && options.frame_count == FrameCount::Strict {
                let t = self.lx.peek_token();
                return Err(self.error(t.as_ref(), format!("end of file after {declared} frames (as `Frames:` on line {frames_line} says)")));
            }
            let line = self.lx.line();
            let mut count = 0;
            while let Some(t) = self.lx.next_on_line() {
                if count == channels {
                    return Err(self.error(Some(&t), format!("end of frame {} after {channels} values", frames + 1)));
                }
                values.push(self.number(Some(t), "a number")?);
                count += 1;
            }
            if count < channels {
                let column = self.lx.column();
                return Err(self.error_at(line, column, format!("{channels} values in frame {}", frames + 1), format!("{count} values")));
            }
            frames += 1;
            self.lx.next_line();
        }
        if frames < declared && options.frame_count == FrameCount::Strict {
            return Err(self.error_at(
                self.lx.line(),
                self.lx.column(),
                format!("{declared} frames (as `Frames:` on line {frames_line} says)"),
                format!("end of file after {frames} frames"),
            ));
        }
        Ok(Motion::new(frame_time, channels, values).expect("every stored frame has exactly `channels` values"))
    }

    fn motion_without_channels(&mut self, declared: u64, frame_time: f64) -> Result<Motion, ParseError> {
        if declared > 0 {
            return Err(self.error_at(
                self.lx.line(),
                self.lx.column(),
                "at least one CHANNELS declaration in a hierarchy that has frames",
                "a hierarchy with no channels",
            ));
        }
        if self.lx.skip_empty_lines() {
            let t = self.lx.peek_token();
            return Err(self.error(t.as_ref(), "end of file (the hierarchy has no channels)"));
        }
        Ok(Motion::without_channels(frame_time, 0))
    }
}

/// Parses a finite decimal number (`12`, `-.5`, `1.42391e-05`); rejects `inf`, `nan` and
/// anything that overflows.
pub(crate) fn parse_f64(text: &[u8]) -> Option<f64> {
    let first = *text.first()?;
    if !(first.is_ascii_digit() || matches!(first, b'-' | b'+' | b'.')) {
        return None;
    }
    let s = std::str::from_utf8(text).ok()?;
    let v: f64 = s.parse().ok()?;
    v.is_finite().then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(s: &str) -> Result<Bvh, ParseError> {
        parse(s.as_bytes(), "t.bvh", ParseOptions::default())
    }

    const MINIMAL: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Chest\n\t{\n\t\tOFFSET 0 5 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 3 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0083333\n1 2 3 4 5 6 7 8 9\n-1 -2 -3 -4 -5 -6 -7 -8 -9\n";

    #[test]
    fn minimal_file_parses() {
        let b = parse_str(MINIMAL).unwrap();
        assert_eq!(b.skeleton.len(), 3);
        assert_eq!(b.skeleton.channel_count(), 9);
        assert_eq!(b.motion.frame_count(), 2);
        assert_eq!(b.motion.frame(1)[8], -9.0);
        assert_eq!(b.skeleton.joint(1).first_channel, 6);
        assert_eq!(b.skeleton.display_name(2), "Chest_End");
    }

    #[test]
    fn glued_tokens_crlf_and_no_trailing_newline() {
        let s = "HIERARCHY\r\nROOT Hips{\r\nOFFSET 0\t0 0\r\nCHANNELS 3 xrotation YROTATION Zrotation\r\nEnd Site Tip{OFFSET 1 0 0}}\r\nMOTION\r\nFrames:1\r\nFrame Time:0.03\r\n1e1 -.5 +2.5E-1";
        let b = parse_str(s).unwrap();
        assert_eq!(b.skeleton.joint(1).name, "Tip");
        assert_eq!(b.motion.frame(0), &[10.0, -0.5, 0.25]);
        assert_eq!(b.motion.frame_time(), 0.03);
    }

    #[test]
    fn several_roots() {
        let s = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n}\nROOT B\n{\nOFFSET 1 0 0\nCHANNELS 1 Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n4 5\n";
        let b = parse_str(s).unwrap();
        assert_eq!(b.skeleton.roots().count(), 2);
        assert_eq!(b.skeleton.joint(1).first_channel, 1);
    }

    fn err(s: &str) -> String {
        parse_str(s).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_line_column_expected_and_found() {
        assert_eq!(err(""), "t.bvh:1:1: expected HIERARCHY, found end of file");
        assert_eq!(err("0.5 1 2\n"), "t.bvh:1:1: expected HIERARCHY, found `0.5`");
        let short_frame = MINIMAL.replace("-7 -8 -9", "-7 -8");
        assert_eq!(err(&short_frame), "t.bvh:20:24: expected 9 values in frame 2, found 8 values");
        let long_frame = MINIMAL.replace("-7 -8 -9", "-7 -8 -9 10");
        assert_eq!(err(&long_frame), "t.bvh:20:28: expected end of frame 2 after 9 values, found `10`");
        let missing = MINIMAL.replace("Frames: 2", "Frames: 3");
        assert!(err(&missing).contains("expected 3 frames (as `Frames:` on line 17 says), found end of file after 2 frames"), "{}", err(&missing));
        let extra = MINIMAL.replace("Frames: 2", "Frames: 1");
        assert_eq!(err(&extra), "t.bvh:20:1: expected end of file after 1 frames (as `Frames:` on line 17 says), found `-1`");
        let bad_channel = MINIMAL.replace("Zrotation Xrotation Yrotation", "Zrotation Xrotation Wrotation");
        assert_eq!(err(&bad_channel), "t.bvh:9:34: expected channel 3 of 3 (Xposition … Zrotation), found `Wrotation`");
        let nan = MINIMAL.replace("4 5 6", "4 nan 6");
        assert_eq!(err(&nan), "t.bvh:19:9: expected a number, found `nan`");
        let huge = MINIMAL.replace("4 5 6", "4 1e999 6");
        assert!(err(&huge).contains("expected a number, found `1e999`"));
        let no_time = MINIMAL.replace("Frame Time: 0.0083333", "Frame Time: -1");
        assert!(err(&no_time).contains("expected a positive frame time in seconds, found `-1`"));
    }

    #[test]
    fn lenient_frame_count_keeps_the_data() {
        let extra = MINIMAL.replace("Frames: 2", "Frames: 1");
        let opts = ParseOptions { frame_count: FrameCount::FromData };
        let b = parse(extra.as_bytes(), "t", opts).unwrap();
        assert_eq!(b.motion.frame_count(), 2);
    }

    #[test]
    fn a_huge_declared_frame_count_does_not_allocate() {
        let s = MINIMAL.replace("Frames: 2", "Frames: 1000000000000");
        // Fails cleanly on the missing frames instead of trying to reserve 10^12 rows.
        assert!(err(&s).contains("expected 1000000000000 frames"));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        // Found by `cargo fuzz` (fuzz/README.md): 4000 nested JOINTs overflowed the stack.
        let text = format!("HIERARCHY\nROOT a{{{}", "JOINT a{".repeat(4000));
        assert!(parse_str(&text).unwrap_err().to_string().contains("at most 256 levels of nested joints"));
        let ok = format!(
            "HIERARCHY\nROOT a{{OFFSET 0 0 0 CHANNELS 1 Xrotation {}{}}}\nMOTION\nFrames: 1\nFrame Time: 1\n{}\n",
            "JOINT a{OFFSET 0 1 0 CHANNELS 1 Xrotation ".repeat(200),
            "}".repeat(200),
            "0 ".repeat(201)
        );
        assert_eq!(parse_str(&ok).unwrap().skeleton.len(), 201);
    }

    #[test]
    fn joint_without_channels_has_no_columns() {
        let s = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\nJOINT Fixed\n{\nOFFSET 0 1 0\nJOINT Leaf\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 5 6\n";
        let b = parse_str(s).unwrap();
        assert!(b.skeleton.joint(1).channels.is_empty());
        assert_eq!(b.skeleton.joint(2).first_channel, 3);
    }

    /// Both frame readers on `text`: the same frames bit for bit, or the same error.
    fn same_either_way(text: &[u8], options: ParseOptions) -> Result<Bvh, ParseError> {
        let fast = parse_with(text, "t.bvh", options, FrameReader::Fast);
        let lexer = parse_with(text, "t.bvh", options, FrameReader::Lexer);
        match (&fast, &lexer) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.skeleton, b.skeleton);
                assert_eq!(a.motion.channels(), b.motion.channels());
                let bits = |m: &Motion| m.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert!(bits(&a.motion) == bits(&b.motion), "the fast path read other values");
            }
            (a, b) => assert_eq!(a.as_ref().err(), b.as_ref().err()),
        }
        fast
    }

    /// MINIMAL's header with `frames` lines of nine values, several chunks long from 30 000 on.
    fn long_capture(frames: usize, line_break: &str) -> String {
        let header = MINIMAL.split("1 2 3 4 5 6").next().unwrap().replace("Frames: 2", &format!("Frames: {frames}"));
        let mut s = header.replace('\n', line_break);
        for f in 0..frames {
            let (k, x) = (f % 997, (f % 997) as f64 * 0.37);
            s += &format!("{k} -{x:.6} {:e} 1.42391e-05 0 -0 +{x:.3}\t.5 {k}.{line_break}", x * 1e-7);
            if f % 5000 == 0 {
                s += line_break; // a blank line now and then
            }
        }
        s
    }

    #[test]
    fn the_fast_path_reads_every_line_ending_in_parallel_chunks_as_the_lexer_does() {
        for line_break in ["\n", "\r\n", "\r"] {
            let text = long_capture(30_000, line_break);
            assert!(text.len() > 4 * frames::CHUNK_BYTES);
            let b = same_either_way(text.as_bytes(), ParseOptions::default()).unwrap();
            assert_eq!(b.motion.frame_count(), 30_000);
            assert_eq!(b.motion.frame(29_999)[0], (29_999 % 997) as f64);
        }
        let lenient = ParseOptions { frame_count: FrameCount::FromData };
        let more = long_capture(30_000, "\n").replace("Frames: 30000", "Frames: 7");
        assert_eq!(same_either_way(more.as_bytes(), lenient).unwrap().motion.frame_count(), 30_000);
    }

    #[test]
    fn the_first_error_in_the_file_is_reported_whichever_chunk_holds_it() {
        let text = long_capture(30_000, "\r\n");
        let lines: Vec<&str> = text.split("\r\n").collect();
        let first_frame_line = lines.iter().position(|l| l.starts_with("0 -0.000000")).unwrap();
        // Break a late frame and a later one: the late one is named, at its own line.
        let mut broken = lines.clone();
        let late = first_frame_line + 25_000;
        broken[late] = "1 2 3 4 x 6 7 8 9";
        broken[late + 3000] = "1 2";
        let e = same_either_way(broken.join("\r\n").as_bytes(), ParseOptions::default()).unwrap_err();
        assert_eq!((e.line, e.column, e.found.as_str()), (late + 1, 9, "`x`"));
        // A `Frames:` count that ends before the broken frame is the first error instead.
        let short = broken.join("\r\n").replace("Frames: 30000", "Frames: 100");
        let e = same_either_way(short.as_bytes(), ParseOptions::default()).unwrap_err();
        assert!(e.expected.starts_with("end of file after 100 frames"), "{e}");
        let long = broken.join("\r\n").replace("Frames: 30000", "Frames: 30001");
        let e = same_either_way(long.as_bytes(), ParseOptions::default()).unwrap_err();
        assert_eq!(e.line, late + 1);
    }

    #[test]
    fn unusual_bytes_in_frames_parse_as_before() {
        // Vertical tabs and form feeds separate values for the lexer; the fast path leaves them to it.
        let odd = MINIMAL.replace("4 5 6", "4\x0b5\x0c6").replace("-7 -8", "-7 {-8");
        assert!(same_either_way(odd.as_bytes(), ParseOptions::default()).is_err());
        let odd = MINIMAL.replace("4 5 6", "4\x0b5\x0c6");
        assert_eq!(same_either_way(odd.as_bytes(), ParseOptions::default()).unwrap().motion.frame(0)[4], 5.0);
        for cut in 0..MINIMAL.len() {
            let _ = same_either_way(&MINIMAL.as_bytes()[..cut], ParseOptions::default());
        }
    }

    /// Every real capture: the fast path reads exactly what the lexer reads (bit for bit), or
    /// fails with the same error.
    #[test]
    fn both_frame_readers_agree_on_every_real_file() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut dirs = vec![root.join("fixtures/bvh")];
        let shared = root.join("../shared/data/bvh");
        if shared.is_dir() {
            dirs.push(shared);
        } else if std::env::var_os("MOCAPSIM_REQUIRE_SHARED").is_some() {
            panic!("MOCAPSIM_REQUIRE_SHARED is set but {} does not exist", shared.display());
        }
        let mut files = 0;
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    dirs.push(path);
                } else if path.extension().is_some_and(|e| e == "bvh") {
                    let bytes = std::fs::read(&path).unwrap();
                    for frame_count in [FrameCount::Strict, FrameCount::FromData] {
                        let _ = same_either_way(&bytes, ParseOptions { frame_count });
                    }
                    files += 1;
                }
            }
        }
        assert!(files >= 3);
    }
}
