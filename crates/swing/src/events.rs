//! Swing events found from the motion alone (no club in the data): the hands' height and speed
//! and the lead arm's direction mark them.
//!
//! - address: the last frame before the backswing where the hands are still (below 3 % of their
//!   peak speed), looked for from the first frame where they move slower than 5 % of the
//!   stature per second (a capture may open on a reference pose);
//! - takeaway: the first frame after address with the hands 5 % of the stature away from where
//!   they were at address (about 9 cm for a 1.8 m person);
//! - mid-backswing / mid-downswing (GolfDB's "lead arm parallel"): the lead arm (shoulder to
//!   wrist) crossing the horizontal on the way up and on the way down;
//! - top: where the hands turn at their highest before their fastest (the slowest frame within
//!   1 % of the stature of their highest point);
//! - impact: the hands' lowest point between the top and a tenth of a second after their fastest;
//! - finish: after impact, where the hands come to rest: their slowest frame in the stretch that
//!   starts where they first fall below 10 % of the peak speed and lasts while below 15 %.
//!
//! GolfDB's toe-up and mid-follow-through are club positions and cannot be told without a club.

use std::collections::BTreeMap;
use std::path::Path;

use crate::features::Features;
use crate::swing_error::SwingError;

/// The events in swing order, as named in files and reports.
pub const EVENT_NAMES: [&str; 7] = [
    "address",
    "takeaway",
    "mid_backswing",
    "top",
    "mid_downswing",
    "impact",
    "finish",
];

/// The lead side of a golfer: left for a right-handed one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lead {
    Left,
    Right,
}

impl Lead {
    /// The index of the lead arm in [`crate::FrameFeatures::arms`].
    pub fn arm(self) -> usize {
        match self {
            Lead::Left => 0,
            Lead::Right => 1,
        }
    }
}

/// Frames of the events of one swing, in swing order.
#[derive(Clone, Debug, PartialEq)]
pub struct Events {
    pub address: usize,
    pub takeaway: usize,
    pub mid_backswing: usize,
    pub top: usize,
    pub mid_downswing: usize,
    pub impact: usize,
    pub finish: usize,
}

impl Events {
    /// `(name, frame)` in swing order.
    pub fn named(&self) -> [(&'static str, usize); 7] {
        let frames = [
            self.address,
            self.takeaway,
            self.mid_backswing,
            self.top,
            self.mid_downswing,
            self.impact,
            self.finish,
        ];
        std::array::from_fn(|i| (EVENT_NAMES[i], frames[i]))
    }

    /// Finds the events of a swing, or says why the motion is not one.
    pub fn detect(features: &Features) -> Result<Events, SwingError> {
        let not_a_swing = |why: &str| Err(SwingError::NotASwing(why.to_string()));
        let n = features.len();
        if n < 3 {
            return not_a_swing("fewer than 3 frames");
        }
        let speed = features.hand_speeds();
        let height: Vec<f64> = features
            .frames
            .iter()
            .map(|f| f64::from(f.hands.y))
            .collect();
        // A capture may open on a reference pose that jumps to the address: the swing is looked
        // for from the first moment the hands are still.
        let Some(still) = (0..n).find(|&i| speed[i] < 0.05 * features.stature) else {
            return not_a_swing("the hands are never still (a swing starts from a still address)");
        };
        let fastest = argmax(&speed, still..n);
        let peak = speed[fastest];
        let highest = argmax(&height, still..fastest.max(still + 1));
        let rise = height[highest]
            - height[still..=highest]
                .iter()
                .copied()
                .fold(f64::MAX, f64::min);
        if rise < 0.25 * features.stature {
            return not_a_swing(&format!(
                "the hands never rise a quarter of the body's height before their fastest \
                 (they rise {:.0} % of it); a swing takes them above the shoulders",
                100.0 * rise / features.stature
            ));
        }
        // The hands may pause near their highest point: the top is where they turn, the
        // slowest frame within 1 % of the stature of the highest.
        let top = (still..fastest)
            .filter(|&i| height[i] >= height[highest] - 0.01 * features.stature)
            .fold(
                highest,
                |best, i| if speed[i] < speed[best] { i } else { best },
            );
        let after = (fastest + features.frame_rate as usize / 10 + 1).min(n);
        let impact = argmin(&height, top..after);
        let backswing_fastest = argmax(&speed, still..top);
        let address = (still..=backswing_fastest)
            .rev()
            .find(|&i| speed[i] < 0.03 * peak)
            .unwrap_or(still);
        let start = features.frames[address].hands;
        let takeaway = (address..top)
            .find(|&i| {
                f64::from(features.frames[i].hands.distance(start)) > 0.05 * features.stature
            })
            .unwrap_or(top);
        let Some(rest) = (impact..n).find(|&i| speed[i] < 0.10 * peak) else {
            return not_a_swing("the hands never come to rest after impact (no finish)");
        };
        let resting = (rest..n).take_while(|&i| speed[i] < 0.15 * peak).count();
        let finish = argmin(&speed, rest..rest + resting);
        let lead = lead_side(features, address, top).arm();
        let arm_rise = |i: usize| {
            let arm = features.frames[i].arms[lead];
            f64::from((arm.wrist - arm.shoulder).normalize_or_zero().y)
        };
        let mid_backswing = (takeaway..top).find(|&i| arm_rise(i) >= 0.0).unwrap_or(top);
        let mid_downswing = (top..impact).find(|&i| arm_rise(i) < 0.0).unwrap_or(impact);
        Ok(Events::from_frames([
            address,
            takeaway,
            mid_backswing,
            top,
            mid_downswing,
            impact,
            finish,
        ]))
    }

    /// Events read from a TOML file of `name = frame` lines: every event named, frames in swing
    /// order and within the motion's `frames`.
    pub fn load(path: &Path, frames: usize) -> Result<Events, SwingError> {
        let text = body::read_text(path)?;
        Events::parse(&text, path, frames)
    }

    pub fn parse(text: &str, path: &Path, frames: usize) -> Result<Events, SwingError> {
        let error = |span: Option<std::ops::Range<usize>>, message: String| {
            let start = span.map_or(0, |s| s.start).min(text.len());
            let before = &text[..start];
            SwingError::EventsFile {
                file: path.to_path_buf(),
                line: before.matches('\n').count() + 1,
                column: before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1,
                message,
            }
        };
        let table: BTreeMap<toml::Spanned<String>, toml::Spanned<toml::Value>> =
            toml::from_str(text).map_err(|e| error(e.span(), e.message().to_string()))?;
        let mut found: BTreeMap<&str, usize> = BTreeMap::new();
        for (name, value) in &table {
            let Some(known) = EVENT_NAMES.iter().find(|n| **n == name.get_ref().as_str()) else {
                return Err(error(
                    Some(name.span()),
                    format!(
                        "unknown event \"{}\"; expected one of {}",
                        name.get_ref(),
                        EVENT_NAMES.join(", ")
                    ),
                ));
            };
            let frame = value
                .get_ref()
                .as_integer()
                .filter(|f| (0..frames as i64).contains(f))
                .ok_or_else(|| {
                    error(
                        Some(value.span()),
                        format!(
                            "{known}: expected a frame number from 0 to {}",
                            frames.saturating_sub(1)
                        ),
                    )
                })?;
            found.insert(known, frame as usize);
        }
        let mut ordered = [0; 7];
        for (i, name) in EVENT_NAMES.iter().enumerate() {
            ordered[i] = *found
                .get(name)
                .ok_or_else(|| error(None, format!("the event \"{name}\" is missing")))?;
            if i > 0 && ordered[i] < ordered[i - 1] {
                return Err(error(
                    None,
                    format!(
                        "{name} (frame {}) comes before {} (frame {}); events must be in swing order",
                        ordered[i],
                        EVENT_NAMES[i - 1],
                        ordered[i - 1]
                    ),
                ));
            }
        }
        Ok(Events::from_frames(ordered))
    }

    /// The events from their frames in [`EVENT_NAMES`] order.
    pub fn from_frames(frames: [usize; 7]) -> Events {
        let [address, takeaway, mid_backswing, top, mid_downswing, impact, finish] = frames;
        Events {
            address,
            takeaway,
            mid_backswing,
            top,
            mid_downswing,
            impact,
            finish,
        }
    }
}

/// Which arm leads: the hands go to the trail side in the backswing, measured along the hip line
/// at address (so the turn does not change it).
pub fn lead_side(features: &Features, address: usize, top: usize) -> Lead {
    let start = &features.frames[address];
    let left = start.hip_line.normalize_or_zero();
    if (features.frames[top].hands - start.hands).dot(left) < 0.0 {
        Lead::Left
    } else {
        Lead::Right
    }
}

fn argmax(values: &[f64], range: std::ops::Range<usize>) -> usize {
    let start = range.start;
    range.fold(
        start,
        |best, i| if values[i] > values[best] { i } else { best },
    )
}

fn argmin(values: &[f64], range: std::ops::Range<usize>) -> usize {
    let start = range.start;
    range.fold(
        start,
        |best, i| if values[i] < values[best] { i } else { best },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "address = 10\ntakeaway = 20\nmid_backswing = 30\ntop = 40\n\
                        mid_downswing = 45\nimpact = 50\nfinish = 90\n";

    #[test]
    fn an_events_file_gives_every_event() {
        let events = Events::parse(FILE, Path::new("e.toml"), 100).unwrap();
        let frames: Vec<usize> = events.named().iter().map(|(_, f)| *f).collect();
        assert_eq!(frames, [10, 20, 30, 40, 45, 50, 90]);
    }

    fn error(text: &str) -> (usize, usize, String) {
        match Events::parse(text, Path::new("e.toml"), 100).unwrap_err() {
            SwingError::EventsFile {
                line,
                column,
                message,
                ..
            } => (line, column, message),
            other => panic!("{other}"),
        }
    }

    #[test]
    fn a_bad_events_file_says_where_and_what() {
        let (line, column, message) = error(&FILE.replace("top = 40", "tip = 40"));
        assert_eq!((line, column), (4, 1));
        assert!(message.contains("unknown event \"tip\""), "{message}");
        let (line, column, message) = error(&FILE.replace("finish = 90", "finish = 100"));
        assert_eq!((line, column), (7, 10));
        assert!(message.contains("from 0 to 99"), "{message}");
        let (_, _, message) = error(&FILE.replace("impact = 50", "impact = 44"));
        assert!(
            message.contains("impact (frame 44) comes before mid_downswing"),
            "{message}"
        );
        let (_, _, message) = error(&FILE.replace("takeaway = 20\n", ""));
        assert!(message.contains("\"takeaway\" is missing"), "{message}");
        let (line, _, _) = error("address = = 3");
        assert_eq!(line, 1);
    }
}
