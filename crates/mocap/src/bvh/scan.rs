//! A streaming scanner over the bytes of a BVH file: words and rest-of-line names for the
//! hierarchy, and a tight loop for the motion's stream of numbers. It holds one fixed buffer,
//! never the whole file, and knows the line and column of every token.

use super::number::{is_space, parse_token, NumberError};
use std::io::{self, Read};

/// Bytes read at a time; also the longest word or line a name may have.
pub(crate) const BUFFER: usize = 1 << 16;

/// A place in the file: 1-based line, and 1-based column counted in bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    pub line: u64,
    pub column: u64,
}

pub(crate) enum ScanError {
    Io(io::Error),
    /// A word or line longer than [`BUFFER`] bytes.
    TooLong(Position),
    /// A motion value that is not a number, or not a finite one.
    Number {
        at: Position,
        error: NumberError,
        token: Vec<u8>,
    },
}

impl From<io::Error> for ScanError {
    fn from(error: io::Error) -> Self {
        ScanError::Io(error)
    }
}

/// A word (or a name line) and where it starts.
pub(crate) struct Word {
    pub at: Position,
    pub text: Vec<u8>,
}

/// How the motion's numbers ended.
pub(crate) struct MotionEnd {
    /// All numbers read, kept or not.
    pub count: u64,
    /// The first number past those kept, if there was one.
    pub first_extra: Option<Position>,
}

pub(crate) struct Scanner<R> {
    reader: R,
    buf: Box<[u8]>,
    /// Next unread byte, and the end of the valid bytes, in `buf`.
    pos: usize,
    end: usize,
    /// Offset in the file of `buf[0]`.
    base: u64,
    line: u64,
    /// Offset in the file of the current line's first byte.
    line_start: u64,
    eof: bool,
    started: bool,
}

impl<R: Read> Scanner<R> {
    pub fn new(reader: R) -> Self {
        Scanner {
            reader,
            buf: vec![0; BUFFER].into_boxed_slice(),
            pos: 0,
            end: 0,
            base: 0,
            line: 1,
            line_start: 0,
            eof: false,
            started: false,
        }
    }

    /// Where the next unread byte is.
    pub fn position(&self) -> Position {
        self.position_of(self.pos)
    }

    fn position_of(&self, index: usize) -> Position {
        let offset = self.base + index as u64;
        Position {
            line: self.line,
            column: offset.saturating_sub(self.line_start) + 1,
        }
    }

    /// Moves the unread bytes to the front and reads more after them. Sets `eof` when the
    /// reader has no more.
    fn fill(&mut self) -> io::Result<()> {
        if self.pos > 0 {
            self.buf.copy_within(self.pos..self.end, 0);
            self.base += self.pos as u64;
            self.end -= self.pos;
            self.pos = 0;
        }
        let Some(free) = self.buf.get_mut(self.end..) else {
            return Ok(());
        };
        if free.is_empty() {
            return Ok(());
        }
        let read = loop {
            match self.reader.read(free) {
                Ok(read) => break read,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        };
        if read == 0 {
            self.eof = true;
        }
        self.end += read;
        if !self.started && self.end >= 3 || self.eof {
            self.skip_byte_order_mark();
        }
        Ok(())
    }

    /// A UTF-8 byte-order mark at the very start is not content (Windows editors write one).
    fn skip_byte_order_mark(&mut self) {
        if !self.started {
            self.started = true;
            if self
                .buf
                .get(..self.end)
                .is_some_and(|b| b.starts_with(b"\xEF\xBB\xBF"))
            {
                self.pos = 3;
                self.line_start = 3;
            }
        }
    }

    fn peek(&mut self) -> io::Result<Option<u8>> {
        while self.pos >= self.end {
            if self.eof {
                return Ok(None);
            }
            self.fill()?;
        }
        Ok(self.buf.get(self.pos).copied())
    }

    fn advance(&mut self, byte: u8) {
        self.pos += 1;
        if byte == b'\n' {
            self.line += 1;
            self.line_start = self.base + self.pos as u64;
        }
    }

    /// Skips white space; `lines` says whether line ends are crossed too.
    fn skip_space(&mut self, lines: bool) -> io::Result<()> {
        while let Some(b) = self.peek()? {
            let skip = if lines {
                is_space(b)
            } else {
                is_space(b) && b != b'\n' && b != b'\r'
            };
            if !skip {
                break;
            }
            self.advance(b);
        }
        Ok(())
    }

    /// Takes bytes from here while `keep` holds, within one buffer's length.
    fn take_while(&mut self, keep: impl Fn(u8) -> bool) -> Result<Word, ScanError> {
        let at = self.position();
        let mut len = 0;
        loop {
            match self.buf.get(self.pos + len..self.end) {
                Some(rest) if !rest.is_empty() => match rest.iter().position(|&b| !keep(b)) {
                    Some(stop) => {
                        len += stop;
                        break;
                    }
                    None => len += rest.len(),
                },
                _ if self.eof => break,
                _ => {
                    if self.pos == 0 && self.end == self.buf.len() {
                        return Err(ScanError::TooLong(at));
                    }
                    self.fill()?;
                }
            }
        }
        let text = self
            .buf
            .get(self.pos..self.pos + len)
            .unwrap_or(&[])
            .to_vec();
        // The bytes taken hold no line end unless `keep` allowed one; words and names do not.
        self.pos += len;
        Ok(Word { at, text })
    }

    /// The next white-space separated word, or `None` at the end of the file.
    pub fn word(&mut self) -> Result<Option<Word>, ScanError> {
        self.skip_space(true)?;
        if self.peek()?.is_none() {
            return Ok(None);
        }
        self.take_while(|b| !is_space(b)).map(Some)
    }

    /// The rest of the current line, trimmed (a joint name may hold spaces and colons).
    pub fn rest_of_line(&mut self) -> Result<Word, ScanError> {
        self.skip_space(false)?;
        let mut word = self.take_while(|b| b != b'\n' && b != b'\r')?;
        while word.text.last().is_some_and(|&b| is_space(b)) {
            word.text.pop();
        }
        Ok(word)
    }

    /// Reads numbers to the end of the file, keeping the first `keep` in `out` and counting
    /// the rest.
    pub fn motion(&mut self, out: &mut Vec<f32>, keep: u64) -> Result<MotionEnd, ScanError> {
        let mut end = MotionEnd {
            count: 0,
            first_extra: None,
        };
        loop {
            // Up to the last white space in the buffer every token is whole; at the end of the
            // file so is the last one.
            let complete = match self.buf.get(self.pos..self.end) {
                _ if self.eof => self.end,
                Some(rest) => match rest.iter().rposition(|&b| is_space(b)) {
                    Some(last) => self.pos + last + 1,
                    None if self.pos == 0 && self.end == self.buf.len() => {
                        return Err(ScanError::TooLong(self.position()));
                    }
                    None => self.pos,
                },
                None => self.pos,
            };
            self.numbers_until(complete, out, keep, &mut end)?;
            if self.eof && self.pos >= self.end {
                return Ok(end);
            }
            self.fill()?;
        }
    }

    /// The hot loop: every token in `buf[pos..complete]` is whole.
    fn numbers_until(
        &mut self,
        complete: usize,
        out: &mut Vec<f32>,
        keep: u64,
        end: &mut MotionEnd,
    ) -> Result<(), ScanError> {
        let bytes = self.buf.get(..complete).unwrap_or(&[]);
        let mut i = self.pos;
        while let Some(&b) = bytes.get(i) {
            if is_space(b) {
                i += 1;
                if b == b'\n' {
                    self.line += 1;
                    self.line_start = self.base + i as u64;
                }
                continue;
            }
            let token = bytes.get(i..).unwrap_or(&[]);
            let (value, len) = parse_token(token);
            match value {
                Ok(value) if end.count < keep => out.push(value),
                Ok(_) => {
                    if end.first_extra.is_none() {
                        end.first_extra = Some(self.position_of(i));
                    }
                }
                Err(error) => {
                    let at = self.position_of(i);
                    let token = token.get(..len.min(64)).unwrap_or(&[]).to_vec();
                    self.pos = i;
                    return Err(ScanError::Number { at, error, token });
                }
            }
            end.count += 1;
            i += len;
        }
        self.pos = i;
        Ok(())
    }
}
