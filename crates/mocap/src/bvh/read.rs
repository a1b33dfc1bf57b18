//! The BVH reader: the hierarchy word by word (iteratively, so nesting costs no stack), then
//! the motion as one stream of numbers, checked against the `Frames:` count.

use super::model::{Bvh, Channel, ModelError, Skeleton};
use super::number::{parse_count, parse_f64, parse_token, NumberError};
use super::scan::{Position, ScanError, Scanner, Word, BUFFER};
use glam::Vec3;
use std::fmt;
use std::io::Read;
use std::path::Path;

/// The motion storage reserved up front is at most this many values (64 MiB); past it, it
/// grows as data arrives, so a header claiming 10^12 frames costs nothing.
const RESERVE_CAP: u64 = 1 << 24;

#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{file}: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}:{}:{}: {problem}", at.line, at.column)]
    Syntax {
        file: String,
        at: Position,
        problem: Problem,
    },
}

/// What is wrong at a place in the file.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum Problem {
    #[error("expected {expected}, found {found}")]
    Expected {
        expected: &'static str,
        found: Found,
    },
    #[error("expected {expected}, found {found}, which is not a finite number")]
    NotFinite {
        expected: &'static str,
        found: Found,
    },
    #[error("a word or line longer than {BUFFER} bytes")]
    TooLong,
    #[error("the joint name is not UTF-8 text")]
    NameNotUtf8,
    #[error("expected a channel count from 0 to 6, found {found}")]
    ChannelCount { found: Found },
    #[error(
        "`Frames: {declared}` (line {declared_line}) disagrees with the data: {values} values \
         are {frames} frames of {channels} channels{rest}",
        frames = .values / .channels,
        rest = leftover(.values, .channels)
    )]
    FrameCount {
        declared: u64,
        declared_line: u64,
        values: u64,
        channels: u64,
    },
    #[error("{0}")]
    Model(#[from] ModelError),
}

fn leftover(values: &u64, channels: &u64) -> String {
    match values % channels {
        0 => String::new(),
        rest => format!(" and {rest} values more"),
    }
}

/// A token as an error shows it: quoted, shortened, or the end of the file.
#[derive(Debug, PartialEq)]
pub struct Found(Option<String>);

impl Found {
    fn of(bytes: &[u8]) -> Found {
        let mut text: String = String::from_utf8_lossy(bytes).chars().take(40).collect();
        if bytes.len() > text.len() {
            text.push('…');
        }
        Found(Some(text))
    }
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Some(text) => write!(f, "{text:?}"),
            None => f.write_str("the end of the file"),
        }
    }
}

/// Reads a BVH file from disk.
pub fn read_file(path: &Path) -> Result<Bvh, ReadError> {
    let file = path.display().to_string();
    let io = |source| ReadError::Io {
        file: file.clone(),
        source,
    };
    let handle = std::fs::File::open(path).map_err(io)?;
    let size = handle.metadata().map_err(io)?.len();
    Reader::new(handle, &file, Some(size)).read()
}

/// Reads BVH text from any reader (streamed, never held whole); `file` names it in errors.
pub fn read(reader: impl Read, file: &str) -> Result<Bvh, ReadError> {
    Reader::new(reader, file, None).read()
}

struct Reader<'a, R> {
    scan: Scanner<R>,
    file: &'a str,
    size: Option<u64>,
}

type Result<T, E = ReadError> = std::result::Result<T, E>;

impl<'a, R: Read> Reader<'a, R> {
    fn new(reader: R, file: &'a str, size: Option<u64>) -> Self {
        Reader {
            scan: Scanner::new(reader),
            file,
            size,
        }
    }

    fn read(mut self) -> Result<Bvh> {
        self.keyword("HIERARCHY", "HIERARCHY (the first word of a BVH file)")?;
        let skeleton = self.hierarchy()?;
        self.motion(skeleton)
    }

    fn fail(&self, at: Position, problem: Problem) -> ReadError {
        ReadError::Syntax {
            file: self.file.to_owned(),
            at,
            problem,
        }
    }

    fn scan_error(&self, error: ScanError) -> ReadError {
        match error {
            ScanError::Io(source) => ReadError::Io {
                file: self.file.to_owned(),
                source,
            },
            ScanError::TooLong(at) => self.fail(at, Problem::TooLong),
            ScanError::Number { at, error, token } => {
                let found = Found::of(&token);
                let expected = "a motion value (a number)";
                self.fail(at, number_problem(error, expected, found))
            }
        }
    }

    /// The next word; the end of the file is an error expecting `expected`.
    fn word(&mut self, expected: &'static str) -> Result<Word> {
        match self.scan.word() {
            Ok(Some(word)) => Ok(word),
            Ok(None) => {
                let at = self.scan.position();
                Err(self.fail(at, expect(expected, Found(None))))
            }
            Err(e) => Err(self.scan_error(e)),
        }
    }

    fn keyword(&mut self, keyword: &str, expected: &'static str) -> Result<Word> {
        let word = self.word(expected)?;
        if is(&word, keyword) {
            Ok(word)
        } else {
            Err(self.fail(word.at, expect(expected, Found::of(&word.text))))
        }
    }

    fn number(&mut self, expected: &'static str) -> Result<f32> {
        let word = self.word(expected)?;
        match parse_token(&word.text).0 {
            Ok(value) => Ok(value),
            Err(e) => Err(self.fail(word.at, number_problem(e, expected, Found::of(&word.text)))),
        }
    }

    fn vector(&mut self, what: [&'static str; 3]) -> Result<Vec3> {
        let [x, y, z] = what;
        Ok(Vec3::new(self.number(x)?, self.number(y)?, self.number(z)?))
    }

    /// Joints until `MOTION`. Open joints are a stack, not recursion.
    fn hierarchy(&mut self) -> Result<Skeleton> {
        let mut skeleton = Skeleton::new();
        let mut open: Vec<usize> = Vec::new();
        let mut pending: Option<Word> = None;
        loop {
            let expected = match (open.is_empty(), skeleton.joints().is_empty()) {
                (true, true) => "ROOT",
                (true, false) => "ROOT or MOTION",
                (false, _) => "JOINT, End Site or `}`",
            };
            let word = match pending.take() {
                Some(word) => word,
                None => self.word(expected)?,
            };
            let parent = open.last().copied();
            if is(&word, "MOTION") && parent.is_none() && !skeleton.joints().is_empty() {
                return Ok(skeleton);
            } else if is(&word, "ROOT") && parent.is_none()
                || is(&word, "JOINT") && parent.is_some()
            {
                let (joint, next) = self.joint(&mut skeleton, word.at, parent)?;
                open.push(joint);
                pending = Some(next);
            } else if is(&word, "End") && parent.is_some() {
                self.end_site(&mut skeleton, word.at, parent)?;
            } else if is(&word, "}") && parent.is_some() {
                open.pop();
            } else {
                return Err(self.fail(word.at, expect(expected, Found::of(&word.text))));
            }
        }
    }

    /// After `ROOT` or `JOINT`: the name, `{`, then OFFSET and CHANNELS in either order.
    /// Returns the joint and the word after its header.
    fn joint(
        &mut self,
        skeleton: &mut Skeleton,
        at: Position,
        parent: Option<usize>,
    ) -> Result<(usize, Word)> {
        let name_line = self.scan.rest_of_line().map_err(|e| self.scan_error(e))?;
        let mut name = name_line.text.as_slice();
        // `JOINT Hips {` opens the block on the name's line.
        let brace_on_name_line = name.ends_with(b"{");
        if brace_on_name_line {
            name = name.get(..name.len() - 1).unwrap_or(&[]).trim_ascii_end();
        }
        if name.is_empty() {
            return Err(self.fail(name_line.at, expect("a joint name", Found(None))));
        }
        let name = std::str::from_utf8(name)
            .map_err(|_| self.fail(name_line.at, Problem::NameNotUtf8))?
            .to_owned();
        if !brace_on_name_line {
            self.keyword("{", "`{` opening the joint's block")?;
        }
        let mut offset = None;
        let mut channels = None;
        let next = loop {
            let expected = "OFFSET, CHANNELS, JOINT, End Site or `}`";
            let word = self.word(expected)?;
            if is(&word, "OFFSET") && offset.is_none() {
                offset =
                    Some(self.vector(["the OFFSET's x", "the OFFSET's y", "the OFFSET's z"])?);
            } else if is(&word, "CHANNELS") && channels.is_none() {
                channels = Some(self.channels()?);
            } else if offset.is_none() {
                return Err(self.fail(word.at, expect("OFFSET", Found::of(&word.text))));
            } else if is(&word, "OFFSET") || is(&word, "CHANNELS") {
                return Err(self.fail(word.at, expect(expected, Found::of(&word.text))));
            } else {
                break word;
            }
        };
        // The loop only ends once OFFSET was read.
        let offset = offset.unwrap_or(Vec3::ZERO);
        let channels = channels.unwrap_or_default();
        let joint = skeleton
            .add_joint(&name, parent, offset, &channels)
            .map_err(|e| self.fail(at, e.into()))?;
        Ok((joint, next))
    }

    fn channels(&mut self) -> Result<Vec<Channel>> {
        let word = self.word("a channel count from 0 to 6")?;
        let count = match parse_count(&word.text) {
            Some(count) if count <= 6 => count,
            _ => {
                let found = Found::of(&word.text);
                return Err(self.fail(word.at, Problem::ChannelCount { found }));
            }
        };
        let mut channels = Vec::new();
        for _ in 0..count {
            let expected = "a channel (Xposition, Yposition, Zposition, Xrotation, Yrotation, \
                            Zrotation)";
            let word = self.word(expected)?;
            match std::str::from_utf8(&word.text)
                .ok()
                .and_then(Channel::from_keyword)
            {
                Some(channel) => channels.push(channel),
                None => return Err(self.fail(word.at, expect(expected, Found::of(&word.text)))),
            }
        }
        Ok(channels)
    }

    /// After `End`: `Site { OFFSET x y z }`.
    fn end_site(
        &mut self,
        skeleton: &mut Skeleton,
        at: Position,
        joint: Option<usize>,
    ) -> Result<()> {
        self.keyword("Site", "Site (after End)")?;
        self.keyword("{", "`{` opening the End Site's block")?;
        self.keyword("OFFSET", "OFFSET (the End Site's)")?;
        let offset = self.vector([
            "the End Site OFFSET's x",
            "the End Site OFFSET's y",
            "the End Site OFFSET's z",
        ])?;
        self.keyword("}", "`}` closing the End Site's block")?;
        if let Some(joint) = joint {
            skeleton
                .set_end_site(joint, offset)
                .map_err(|e| self.fail(at, e.into()))?;
        }
        Ok(())
    }

    /// `Frames: N`, `Frame Time: T`, then the values, which must be N whole frames.
    fn motion(&mut self, skeleton: Skeleton) -> Result<Bvh> {
        let frames_word = self.word("Frames:")?;
        let declared_line = frames_word.at.line;
        let count_word = self.after_label(frames_word, b"Frames:", "Frames:")?;
        let declared = parse_count(&count_word.text).ok_or_else(|| {
            let found = Found::of(&count_word.text);
            self.fail(
                count_word.at,
                expect("a frame count (a whole number)", found),
            )
        })?;
        self.keyword("Frame", "Frame Time:")?;
        let time_word = self.word("Time:")?;
        let time_word = self.after_label(time_word, b"Time:", "Time: (of Frame Time:)")?;
        let expected = "a frame time in seconds";
        let frame_time = parse_f64(&time_word.text).map_err(|e| {
            self.fail(
                time_word.at,
                number_problem(e, expected, Found::of(&time_word.text)),
            )
        })?;
        let channels = skeleton.channel_count() as u64;
        if channels == 0 {
            return Err(self.fail(count_word.at, ModelError::NoChannels.into()));
        }
        if frame_time <= 0.0 {
            let problem = ModelError::BadFrameTime {
                seconds: frame_time,
            }
            .into();
            return Err(self.fail(time_word.at, problem));
        }
        let wanted = declared.saturating_mul(channels);
        // Each value takes at least two bytes of the file (a digit and a separator).
        let plausible = self.size.map_or(RESERVE_CAP, |size| size / 2);
        let reserve = wanted.min(plausible).min(RESERVE_CAP);
        let mut motion = Vec::with_capacity(usize::try_from(reserve).unwrap_or(0));
        let end = self
            .scan
            .motion(&mut motion, wanted)
            .map_err(|e| self.scan_error(e))?;
        if end.count != wanted {
            let at = end.first_extra.unwrap_or_else(|| self.scan.position());
            let problem = Problem::FrameCount {
                declared,
                declared_line,
                values: end.count,
                channels,
            };
            return Err(self.fail(at, problem));
        }
        motion.shrink_to_fit();
        Bvh::new(skeleton, frame_time, motion).map_err(|e| self.fail(count_word.at, e.into()))
    }

    /// `Label: value` or `Label:value`: the value's word.
    fn after_label(&mut self, word: Word, label: &[u8], expected: &'static str) -> Result<Word> {
        let text = &word.text;
        let matches = text.len() >= label.len()
            && text
                .get(..label.len())
                .is_some_and(|t| t.eq_ignore_ascii_case(label));
        if !matches {
            return Err(self.fail(word.at, expect(expected, Found::of(text))));
        }
        match text.get(label.len()..) {
            Some(rest) if !rest.is_empty() => Ok(Word {
                at: Position {
                    line: word.at.line,
                    column: word.at.column + label.len() as u64,
                },
                text: rest.to_vec(),
            }),
            _ => self.word("a number after the label"),
        }
    }
}

fn is(word: &Word, keyword: &str) -> bool {
    word.text.eq_ignore_ascii_case(keyword.as_bytes())
}

fn expect(expected: &'static str, found: Found) -> Problem {
    Problem::Expected { expected, found }
}

fn number_problem(error: NumberError, expected: &'static str, found: Found) -> Problem {
    match error {
        NumberError::NotNumber => Problem::Expected { expected, found },
        NumberError::NotFinite => Problem::NotFinite { expected, found },
    }
}
