//! The seed's `data.txt`: 5 lines of 15 angles. Line 1 is the initial pose; lines 2–5 are the
//! changes over key intervals 1–4; intervals 5–8 reuse them with left and right exchanged.

use crate::clip::{Clip, Keyframe, Repeat};
use body::{Axis, Part, Pose};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub const COLUMNS: usize = body::skeleton::SEED_PART_COUNT;
pub const LINES: usize = 5;

/// The seed's own walk (thesis §5.2.1), built in.
pub const SEED_WALK: &str = "\
0.0 0.0 0.0 40.0 -8.0 50.0 -30.0 0.0 0.0 -40.0 -8.0 0.0 30.0 0.0 0.0
0.0 0.0 0.0 -25.0 0.0 10.0 15.0 15.0 0.0 20.0 -17.0 -30.0 5.0 5.0 0.0
0.0 0.0 0.0 -15.0 -32.0 -10.0 20.0 -15.0 0.0 20.0 -15.0 80.0 -65.0 85.0 0.0
0.0 0.0 0.0 -20.0 15.0 -80.0 5.0 10.0 0.0 15.0 32.0 -10.0 -25.0 -40.0 0.0
0.0 0.0 0.0 -20.0 17.0 30.0 20.0 -10.0 0.0 25.0 0.0 10.0 25.0 -50.0 0.0
";

/// The numbers of a `data.txt`, columns in [`Part`] order (head, upbody, lobody, l_uparm, …).
#[derive(Clone, Debug, PartialEq)]
pub struct SeedWalk {
    pub initial: [f32; COLUMNS],
    pub changes: [[f32; COLUMNS]; 4],
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DataError {
    #[error(transparent)]
    Input(#[from] body::InputError),
    #[error("{path}:{line}: expected {COLUMNS} numbers, found {found}")]
    Count {
        path: PathBuf,
        line: usize,
        found: usize,
    },
    #[error("{path}:{line}:{column}: expected a number, found `{text}`")]
    NotANumber {
        path: PathBuf,
        line: usize,
        column: usize,
        text: String,
    },
    #[error("{path}:{line}:{column}: expected a finite number, found `{text}`")]
    NotFinite {
        path: PathBuf,
        line: usize,
        column: usize,
        text: String,
    },
    #[error("{path}: expected {LINES} lines of angles (the initial pose and 4 key intervals), found {found}")]
    Lines { path: PathBuf, found: usize },
}

impl SeedWalk {
    pub fn builtin() -> SeedWalk {
        SeedWalk::parse(SEED_WALK, Path::new("<built-in seed walk>"))
            .unwrap_or_else(|e| unreachable!("the built-in walk is valid: {e}"))
    }

    pub fn load(path: &Path) -> Result<SeedWalk, DataError> {
        SeedWalk::parse(&body::read_text(path)?, path)
    }

    /// Parses the text of a `data.txt`; blank lines are skipped, `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<SeedWalk, DataError> {
        let mut rows = Vec::with_capacity(LINES);
        for (index, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let line_number = index + 1;
            if rows.len() == LINES {
                return Err(DataError::Lines {
                    path: path.to_path_buf(),
                    found: rows.len() + 1 + count_rest(text, index),
                });
            }
            rows.push(parse_row(line, line_number, path)?);
        }
        if rows.len() != LINES {
            return Err(DataError::Lines {
                path: path.to_path_buf(),
                found: rows.len(),
            });
        }
        Ok(SeedWalk {
            initial: rows[0],
            changes: [rows[1], rows[2], rows[3], rows[4]],
        })
    }

    /// The seed's `test.txt` echo: the numbers read, in the same layout. Reading it back gives
    /// the same numbers (each is written in its shortest exact form).
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        for row in std::iter::once(&self.initial).chain(self.changes.iter()) {
            let line: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            let _ = writeln!(out, "{}", line.join("\t"));
        }
        out
    }

    /// The walk as a periodic clip: 8 key intervals of one second each (so `--frames N` gives N
    /// frames per key interval), angles summed from the changes once per key.
    pub fn to_clip(&self, name: &str) -> Clip {
        let mut angles = self.initial;
        let mut keys = vec![key_at(0.0, &angles)];
        for interval in 0..8 {
            let change = &self.changes[interval % 4];
            for &part in Part::seed_columns() {
                // Intervals 5–8: each side takes the other side's change.
                let source = if interval < 4 { part } else { part.mirror() };
                angles[part.index()] += change[source.index()];
            }
            keys.push(key_at((interval + 1) as f32, &angles));
        }
        Clip {
            name: name.to_string(),
            repeat: Repeat::Loop,
            keys,
            frame_rate: None,
            ground: body::Ground::Contact,
        }
    }
}

fn key_at(time: f32, angles: &[f32; COLUMNS]) -> Keyframe {
    let mut pose = Pose::default();
    for &part in Part::seed_columns() {
        pose.set_angle(part, Axis::X, angles[part.index()]);
    }
    Keyframe { time, pose }
}

fn count_rest(text: &str, from_line: usize) -> usize {
    text.lines()
        .skip(from_line + 1)
        .filter(|l| !l.trim().is_empty())
        .count()
}

fn parse_row(line: &str, line_number: usize, path: &Path) -> Result<[f32; COLUMNS], DataError> {
    let fields: Vec<(usize, &str)> = line
        .split_whitespace()
        .map(|field| (field.as_ptr() as usize - line.as_ptr() as usize + 1, field))
        .collect();
    if fields.len() != COLUMNS {
        return Err(DataError::Count {
            path: path.to_path_buf(),
            line: line_number,
            found: fields.len(),
        });
    }
    let mut row = [0.0; COLUMNS];
    for (slot, (column, text)) in row.iter_mut().zip(fields) {
        let value: f32 = text.parse().map_err(|_| DataError::NotANumber {
            path: path.to_path_buf(),
            line: line_number,
            column,
            text: text.to_string(),
        })?;
        if !value.is_finite() {
            return Err(DataError::NotFinite {
                path: path.to_path_buf(),
                line: line_number,
                column,
                text: text.to_string(),
            });
        }
        *slot = value;
    }
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SeedWalk, DataError> {
        SeedWalk::parse(text, Path::new("data.txt"))
    }

    #[test]
    fn builtin_walk_matches_the_thesis_table() {
        let walk = SeedWalk::builtin();
        assert_eq!(walk.initial[Part::LUpperLeg.index()], -30.0);
        assert_eq!(walk.initial[Part::RUpperArm.index()], -40.0);
        assert_eq!(walk.changes[1][Part::RLowerLeg.index()], 85.0);
    }

    #[test]
    fn echo_reads_back_to_the_same_numbers() {
        let walk = parse(
            "0.5 1e-3 -0 40 -8 50 -30 0 0 -40 -8 0 30 0 0.436364\n"
                .repeat(5)
                .as_str(),
        )
        .unwrap();
        assert_eq!(parse(&walk.to_text()).unwrap(), walk);
        let builtin = SeedWalk::builtin();
        assert_eq!(parse(&builtin.to_text()).unwrap(), builtin);
    }

    #[test]
    fn key_intervals_five_to_eight_exchange_sides() {
        let clip = SeedWalk::builtin().to_clip("walk");
        assert_eq!(clip.keys.len(), 9);
        let at = |key: usize, part: Part| clip.keys[key].pose.angle(part, Axis::X);
        assert_eq!(at(1, Part::LUpperLeg), -15.0);
        // Interval 5 moves the left leg by the right leg's first change (+5).
        assert_eq!(at(5, Part::LUpperLeg) - at(4, Part::LUpperLeg), 5.0);
        assert_eq!(at(5, Part::RUpperLeg) - at(4, Part::RUpperLeg), 15.0);
        assert_eq!(
            clip.keys[8].pose, clip.keys[0].pose,
            "the seed's walk closes"
        );
    }

    #[test]
    fn wrong_counts_name_the_line_and_both_numbers() {
        let error = parse("1 2 3\n").unwrap_err().to_string();
        assert_eq!(error, "data.txt:1: expected 15 numbers, found 3");
        let sixteen = "0 ".repeat(16);
        let error = parse(&format!("{}\n{sixteen}\n", "0 ".repeat(15)))
            .unwrap_err()
            .to_string();
        assert_eq!(error, "data.txt:2: expected 15 numbers, found 16");
        let error = parse(&"0 ".repeat(15)).unwrap_err().to_string();
        assert!(
            error.contains("expected 5 lines") && error.contains("found 1"),
            "{error}"
        );
        let error = parse(&format!("{}\n", "0 ".repeat(15)).repeat(6))
            .unwrap_err()
            .to_string();
        assert!(error.contains("found 6"), "{error}");
    }

    #[test]
    fn bad_numbers_name_line_column_and_text() {
        let line = "0 0 0 40 x 50 -30 0 0 -40 -8 0 30 0 0";
        let error = parse(line).unwrap_err().to_string();
        assert_eq!(error, "data.txt:1:10: expected a number, found `x`");
        let error = parse(&line.replace('x', "inf")).unwrap_err().to_string();
        assert_eq!(
            error,
            "data.txt:1:10: expected a finite number, found `inf`"
        );
        let error = parse(&line.replace('x', "NaN")).unwrap_err().to_string();
        assert!(error.contains("finite"), "{error}");
    }

    #[test]
    fn blank_lines_and_crlf_are_accepted() {
        let text = SEED_WALK.replace('\n', "\r\n\r\n");
        assert_eq!(parse(&text).unwrap(), SeedWalk::builtin());
    }
}
