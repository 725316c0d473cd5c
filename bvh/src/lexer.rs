//! A byte-level tokenizer that tracks line and column.
//!
//! Tokens are runs of non-whitespace bytes; `{` and `}` are always tokens of their own, so
//! `ROOT Hips{` and `}}` lex the same as their spaced forms. `\n`, `\r\n` and a lone `\r` all end
//! a line, which the motion section needs (one frame per line).

/// One token and where it starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token<'a> {
    /// The token's bytes.
    pub text: &'a [u8],
    /// 1-based line.
    pub line: usize,
    /// 1-based byte column.
    pub column: usize,
}

impl Token<'_> {
    /// The token as text (lossy for non-UTF-8 bytes).
    pub fn as_str(&self) -> std::borrow::Cow<'_, str> {
        String::from_utf8_lossy(self.text)
    }

    /// Case-insensitive comparison with an ASCII keyword.
    pub fn is(&self, keyword: &str) -> bool {
        self.text.eq_ignore_ascii_case(keyword.as_bytes())
    }
}

/// Cursor over the input bytes.
#[derive(Debug, Clone)]
pub struct Lexer<'a> {
    src: &'a [u8],
    pos: usize,
    line: usize,
    line_start: usize,
}

fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\x0b' | b'\x0c')
}

fn is_brace(b: u8) -> bool {
    b == b'{' || b == b'}'
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `src`.
    pub fn new(src: &'a [u8]) -> Self {
        Lexer { src, pos: 0, line: 1, line_start: 0 }
    }

    /// Current 1-based line.
    pub fn line(&self) -> usize {
        self.line
    }

    /// Current 1-based column.
    pub fn column(&self) -> usize {
        self.pos - self.line_start + 1
    }

    /// Bytes not yet consumed.
    pub fn remaining(&self) -> usize {
        self.src.len() - self.pos
    }

    /// The input from the cursor on.
    pub(crate) fn rest(&self) -> &'a [u8] {
        &self.src[self.pos..]
    }

    /// Consumes one line break at the cursor if there is one.
    fn eat_line_break(&mut self) -> bool {
        match self.src.get(self.pos) {
            Some(b'\n') => {
                self.pos += 1;
            }
            Some(b'\r') => {
                self.pos += 1;
                if self.src.get(self.pos) == Some(&b'\n') {
                    self.pos += 1;
                }
            }
            _ => return false,
        }
        self.line += 1;
        self.line_start = self.pos;
        true
    }

    /// Skips blanks on the current line only.
    fn skip_blanks(&mut self) {
        while self.src.get(self.pos).is_some_and(|&b| is_blank(b)) {
            self.pos += 1;
        }
    }

    /// Skips all whitespace, line breaks included.
    fn skip_whitespace(&mut self) {
        loop {
            self.skip_blanks();
            if !self.eat_line_break() {
                break;
            }
        }
    }

    fn take_token(&mut self) -> Option<Token<'a>> {
        let start = self.pos;
        let first = *self.src.get(start)?;
        let column = self.column();
        if is_brace(first) {
            self.pos += 1;
        } else {
            while self
                .src
                .get(self.pos)
                // A token ends where `skip_whitespace` would skip (a vertical tab included,
                // which `is_ascii_whitespace` leaves out) or at a brace.
                .is_some_and(|&b| !is_blank(b) && b != b'\n' && b != b'\r' && !is_brace(b))
            {
                self.pos += 1;
            }
        }
        Some(Token { text: &self.src[start..self.pos], line: self.line, column })
    }

    /// The next token anywhere, or `None` at end of input.
    pub fn next_token(&mut self) -> Option<Token<'a>> {
        self.skip_whitespace();
        self.take_token()
    }

    /// The next token on the current line, or `None` if the line (or input) ends first.
    pub fn next_on_line(&mut self) -> Option<Token<'a>> {
        self.skip_blanks();
        match self.src.get(self.pos) {
            None | Some(b'\n') | Some(b'\r') => None,
            Some(_) => self.take_token(),
        }
    }

    /// Moves past the end of the current line; returns false at end of input.
    pub fn next_line(&mut self) -> bool {
        while let Some(&b) = self.src.get(self.pos) {
            if b == b'\n' || b == b'\r' {
                return self.eat_line_break();
            }
            self.pos += 1;
        }
        false
    }

    /// Skips blank lines; returns false when only whitespace is left.
    pub fn skip_empty_lines(&mut self) -> bool {
        self.skip_whitespace();
        self.pos < self.src.len()
    }

    /// Peeks at the next token without consuming it.
    pub fn peek_token(&self) -> Option<Token<'a>> {
        self.clone().next_token()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(src: &str) -> Vec<(String, usize, usize)> {
        let mut lx = Lexer::new(src.as_bytes());
        std::iter::from_fn(|| lx.next_token()).map(|t| (t.as_str().into_owned(), t.line, t.column)).collect()
    }

    #[test]
    fn braces_split_from_names_and_positions_are_tracked() {
        let got = texts("ROOT Hips{\r\n\tOFFSET 1 2 3}\r}");
        let want =
            [("ROOT", 1, 1), ("Hips", 1, 6), ("{", 1, 10), ("OFFSET", 2, 2), ("1", 2, 9), ("2", 2, 11), ("3", 2, 13), ("}", 2, 14), ("}", 3, 1)];
        let want: Vec<_> = want.iter().map(|(s, l, c)| (s.to_string(), *l, *c)).collect();
        assert_eq!(got, want);
    }

    #[test]
    fn next_on_line_stops_at_line_end() {
        let mut lx = Lexer::new(b"1 2 \t\r\n3");
        assert_eq!(lx.next_on_line().unwrap().text, b"1");
        assert_eq!(lx.next_on_line().unwrap().text, b"2");
        assert!(lx.next_on_line().is_none());
        assert!(lx.next_line());
        assert_eq!(lx.next_on_line().unwrap().line, 2);
        assert!(lx.next_on_line().is_none());
        assert!(!lx.next_line());
    }
}
