//! The viewer's named commands: every menu item and shortcut is one, and scripts are lines of them.

use std::fmt;
use std::path::PathBuf;

use body::{Axis, Joint};

use crate::people::Replace;

use Control as C;

/// How the two eyes' images reach the screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StereoMode {
    /// Left image on one refresh, right on the next (shutter glasses).
    FrameSequential,
    /// Red left, cyan right, in one image.
    Anaglyph,
    /// Left half / right half.
    SideBySide,
    /// One eye only.
    Mono,
}

impl StereoMode {
    pub const ALL: [StereoMode; 4] = [
        StereoMode::FrameSequential,
        StereoMode::Anaglyph,
        StereoMode::SideBySide,
        StereoMode::Mono,
    ];

    pub fn name(self) -> &'static str {
        match self {
            StereoMode::FrameSequential => "frame-sequential",
            StereoMode::Anaglyph => "anaglyph",
            StereoMode::SideBySide => "sbs",
            StereoMode::Mono => "mono",
        }
    }

    pub fn parse(text: &str) -> Option<StereoMode> {
        StereoMode::ALL.into_iter().find(|mode| mode.name() == text)
    }
}

impl fmt::Display for StereoMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Switch {
    On,
    Off,
    Toggle,
}

/// One step up or down of a setting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    Up,
    Down,
}

/// A change to the viewer's settings (see [`super::controls::Controls`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Control {
    Rotation(Switch),
    RotationSpeed(Step),
    Animation(Switch),
    /// More or fewer frames between keyframes, in steps of 2.
    Frames(Step),
    Zoom(Step),
    Stereo(Switch),
    StereoMode(StereoMode),
    Magnitude(Step),
    Balance(Step),
    SwapEyes,
    /// A capture's playback speed (¼× to 2×).
    Speed(f32),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    Control(Control),
    /// `size <measure> <value>`: one measure of the body, in its units.
    Size {
        measure: String,
        value: f32,
    },
    SizeRestore,
    /// `name <text>`: the person's name (the size dialog's Name field).
    BodyName(String),
    BodyLoad(PathBuf),
    BodySave(PathBuf),
    /// `person load NAME`: a person from the people library.
    PersonLoad(String),
    /// `person save` (a new person, or the same one unchanged) or `person replace` (also over
    /// a different person of the same name: the confirmation).
    PersonSave(Replace),
    /// `person rename OLD -> NEW`.
    PersonRename {
        old: String,
        new: String,
    },
    /// `person delete NAME`: into the library's trash folder.
    PersonDelete(String),
    /// `limit JOINT AXIS MIN MAX`: one axis's range of motion, degrees.
    Limit {
        joint: Joint,
        axis: Axis,
        min: f32,
        max: f32,
    },
    /// `limit JOINT clamped on|off`: a hard bound (held when played) or a soft one (reported).
    LimitClamped {
        joint: Joint,
        clamped: bool,
    },
    /// `limit restore`: every joint's default ranges, all soft.
    LimitsRestore,
    /// `limit show JOINT AXIS` / `limit show off`: draw that range on the figure (as the joint
    /// limits dialog does while one of its fields has the keyboard).
    LimitShow(Option<(Joint, Axis)>),
    DataLoad(PathBuf),
    ClipLoad(PathBuf),
    /// Any motion file (BVH, clip, data.txt), told by content.
    MotionLoad(PathBuf),
    /// `ghost load FILE`: an expert's swing, aligned to the trainee's, as a ghost.
    GhostLoad(PathBuf),
    /// `ghost on|off|toggle`: show or hide the ghost.
    Ghost(Switch),
    /// `markers load FILE`: a marker trial (TRC or C3D) beside the motion, in the `--set`.
    MarkersLoad(PathBuf),
    /// `markers on|off|toggle`: show or hide the trial's markers and the model's.
    Markers(Switch),
    /// `look skin|mannequin`: the body's surface.
    Look(crate::look::Look),
    /// `ghost beside on|off|toggle`: the ghost beside the trainee, or over it.
    GhostBeside(Switch),
    /// `deviation on|off|toggle`: the trainee's parts coloured by their deviation.
    DeviationColors(Switch),
    /// `event NAME`: to the trainee's swing event (address, top, impact…), paused.
    Event(String),
    /// `step N`: N frames forward (negative: back), then paused.
    StepFrames(i64),
    /// `seek SECONDS`: the time slider.
    Seek(f64),
    /// Let this many frames be presented before the next script line.
    Wait(u32),
    Screenshot(PathBuf),
    Resize {
        width: u32,
        height: u32,
    },
    Fullscreen(Switch),
    Quit,
}

/// What a script line or typed command got wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParseError {
    #[error("unknown command `{0}`; the commands are: {USAGE}")]
    Unknown(String),
    #[error("`{command}` expects {expected}, got `{got}`")]
    BadArgument {
        command: String,
        expected: &'static str,
        got: String,
    },
}

/// The commands a script may use, for error messages and docs/viewer.md.
pub const USAGE: &str = "rotation on|off|toggle|faster|slower, animation on|off|toggle, frames more|fewer, \
zoom in|out, stereo on|off|toggle, stereo mode frame-sequential|anaglyph|sbs|mono, stereo magnitude +|-, \
stereo balance +|-, swap-eyes, size <measure> <value>, size restore, name TEXT, body load|save FILE, \
person load NAME, person save, person replace, person rename OLD -> NEW, person delete NAME, \
limit JOINT x|y|z MIN MAX, limit JOINT clamped on|off, limit restore, limit show JOINT x|y|z|off, data load FILE, \
clip load FILE, motion load FILE, ghost load FILE, ghost on|off|toggle, ghost beside on|off|toggle, markers load FILE, markers on|off|toggle, look skin|mannequin, deviation on|off|toggle, event NAME, play, pause, step N, seek SECONDS, speed X, wait N, screenshot FILE.png, resize W H, fullscreen on|off|toggle, quit";

impl Command {
    /// Parses one command; words are separated by whitespace, file names are the rest of the line.
    pub fn parse(line: &str) -> Result<Command, ParseError> {
        let words: Vec<&str> = line.split_whitespace().collect();
        let bad = |expected: &'static str| ParseError::BadArgument {
            command: words.first().copied().unwrap_or_default().to_string(),
            expected,
            got: words[1..].join(" "),
        };
        let rest_name = |expected: &'static str| -> Result<String, ParseError> {
            let rest = words.get(2..).unwrap_or_default().join(" ");
            if rest.is_empty() {
                Err(bad(expected))
            } else {
                Ok(rest)
            }
        };
        let rest_path = |skip: usize, expected: &'static str| -> Result<PathBuf, ParseError> {
            let rest = words.get(skip..).unwrap_or_default().join(" ");
            if rest.is_empty() {
                Err(bad(expected))
            } else {
                Ok(PathBuf::from(rest))
            }
        };
        match words.as_slice() {
            ["rotation", "faster"] => Ok(Command::Control(C::RotationSpeed(Step::Up))),
            ["rotation", "slower"] => Ok(Command::Control(C::RotationSpeed(Step::Down))),
            ["rotation", switch] => parse_switch(switch)
                .map(|v| Command::Control(C::Rotation(v)))
                .ok_or_else(|| bad("on, off, toggle, faster or slower")),
            ["animation", switch] => parse_switch(switch)
                .map(|v| Command::Control(C::Animation(v)))
                .ok_or_else(|| bad("on, off or toggle")),
            ["frames", "more"] => Ok(Command::Control(C::Frames(Step::Up))),
            ["frames", "fewer"] => Ok(Command::Control(C::Frames(Step::Down))),
            ["zoom", "in"] => Ok(Command::Control(C::Zoom(Step::Up))),
            ["zoom", "out"] => Ok(Command::Control(C::Zoom(Step::Down))),
            ["stereo", "mode", mode] => StereoMode::parse(mode)
                .map(|v| Command::Control(C::StereoMode(v)))
                .ok_or_else(|| bad("mode frame-sequential, anaglyph, sbs or mono")),
            ["stereo", "magnitude", step] => parse_step(step)
                .map(|v| Command::Control(C::Magnitude(v)))
                .ok_or_else(|| bad("magnitude + or -")),
            ["stereo", "balance", step] => parse_step(step)
                .map(|v| Command::Control(C::Balance(v)))
                .ok_or_else(|| bad("balance + or -")),
            ["stereo", switch] => parse_switch(switch)
                .map(|v| Command::Control(C::Stereo(v)))
                .ok_or_else(|| bad("on, off, toggle, mode, magnitude or balance")),
            ["swap-eyes"] => Ok(Command::Control(C::SwapEyes)),
            ["size", "restore"] => Ok(Command::SizeRestore),
            ["size", measure, value] => value
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .map(|value| Command::Size {
                    measure: measure.to_string(),
                    value,
                })
                .ok_or_else(|| bad("a measure name and a positive number")),
            ["name", ..] if words.len() > 1 => Ok(Command::BodyName(words[1..].join(" "))),
            ["body", "load", ..] => rest_path(2, "load FILE or save FILE").map(Command::BodyLoad),
            ["body", "save", ..] => rest_path(2, "load FILE or save FILE").map(Command::BodySave),
            ["person", "load", ..] => rest_name("load NAME").map(Command::PersonLoad),
            ["person", "save"] => Ok(Command::PersonSave(Replace::Never)),
            ["person", "replace"] => Ok(Command::PersonSave(Replace::Confirmed)),
            ["person", "rename", ..] => {
                rest_name("rename OLD -> NEW").and_then(|names| match names.split_once("->") {
                    Some((old, new)) if !old.trim().is_empty() && !new.trim().is_empty() => {
                        Ok(Command::PersonRename {
                            old: old.trim().to_string(),
                            new: new.trim().to_string(),
                        })
                    }
                    _ => Err(bad("rename OLD -> NEW")),
                })
            }
            ["person", "delete", ..] => rest_name("delete NAME").map(Command::PersonDelete),
            ["limit", "restore"] => Ok(Command::LimitsRestore),
            ["limit", "show", "off"] => Ok(Command::LimitShow(None)),
            ["limit", "show", joint, axis] => match (parse_joint(joint), parse_axis(axis)) {
                (Some(joint), Some(axis)) => Ok(Command::LimitShow(Some((joint, axis)))),
                _ => Err(bad("show JOINT x|y|z, or show off")),
            },
            ["limit", joint, "clamped", switch] => {
                match (parse_joint(joint), parse_switch(switch)) {
                    (Some(joint), Some(Switch::On)) => Ok(Command::LimitClamped {
                        joint,
                        clamped: true,
                    }),
                    (Some(joint), Some(Switch::Off)) => Ok(Command::LimitClamped {
                        joint,
                        clamped: false,
                    }),
                    _ => Err(bad("a joint name and clamped on|off")),
                }
            }
            ["limit", joint, axis, min, max] => {
                let degrees = |text: &str| {
                    text.parse::<f32>()
                        .ok()
                        .filter(|v| v.is_finite() && (-360.0..=360.0).contains(v))
                };
                match (
                    parse_joint(joint),
                    parse_axis(axis),
                    degrees(min),
                    degrees(max),
                ) {
                    (Some(joint), Some(axis), Some(min), Some(max)) if min <= max => {
                        Ok(Command::Limit {
                            joint,
                            axis,
                            min,
                            max,
                        })
                    }
                    _ => Err(bad(
                        "a joint name, x, y or z, and MIN <= MAX in degrees from -360 to 360",
                    )),
                }
            }
            ["data", "load", ..] => rest_path(2, "load FILE").map(Command::DataLoad),
            ["clip", "load", ..] => rest_path(2, "load FILE").map(Command::ClipLoad),
            ["motion", "load", ..] => rest_path(2, "load FILE").map(Command::MotionLoad),
            ["look", "skin"] => Ok(Command::Look(crate::look::Look::Skin)),
            ["look", "mannequin"] => Ok(Command::Look(crate::look::Look::Mannequin)),
            ["look", ..] => Err(bad("skin or mannequin")),
            ["ghost", "load", ..] => rest_path(2, "load FILE or on|off|toggle").map(Command::GhostLoad),
            ["ghost", "beside", switch] => parse_switch(switch)
                .map(Command::GhostBeside)
                .ok_or_else(|| bad("beside on, off or toggle")),
            ["ghost", switch] => parse_switch(switch)
                .map(Command::Ghost)
                .ok_or_else(|| bad("load FILE, on, off, toggle or beside")),
            ["markers", "load", ..] => {
                rest_path(2, "load FILE or on|off|toggle").map(Command::MarkersLoad)
            }
            ["markers", switch] => parse_switch(switch)
                .map(Command::Markers)
                .ok_or_else(|| bad("load FILE, on, off or toggle")),
            ["deviation", switch] => parse_switch(switch)
                .map(Command::DeviationColors)
                .ok_or_else(|| bad("on, off or toggle")),
            ["event", name] => swing::EVENT_NAMES
                .iter()
                .find(|event| *event == name)
                .map(|event| Command::Event(event.to_string()))
                .ok_or_else(|| bad("an event: address, takeaway, mid_backswing, top, mid_downswing, impact or finish")),
            ["play"] => Ok(Command::Control(C::Animation(Switch::On))),
            ["pause"] => Ok(Command::Control(C::Animation(Switch::Off))),
            ["step", frames] => frames
                .parse::<i64>()
                .ok()
                .filter(|n| n.unsigned_abs() <= 1_000_000)
                .map(Command::StepFrames)
                .ok_or_else(|| bad("a whole number of frames (negative: back)")),
            ["seek", seconds] => seconds
                .parse::<f64>()
                .ok()
                .filter(|s| s.is_finite() && *s >= 0.0)
                .map(Command::Seek)
                .ok_or_else(|| bad("a time in seconds, 0 or more")),
            ["speed", speed] => speed
                .parse::<f32>()
                .ok()
                .filter(|s| (0.25..=2.0).contains(s))
                .map(|s| Command::Control(C::Speed(s)))
                .ok_or_else(|| bad("a speed from 0.25 to 2")),
            ["wait", frames] => frames
                .parse::<u32>()
                .ok()
                .map(Command::Wait)
                .ok_or_else(|| bad("a whole number of frames")),
            ["screenshot", ..] => rest_path(1, "a file name").map(Command::Screenshot),
            ["resize", width, height] => match (width.parse::<u32>(), height.parse::<u32>()) {
                (Ok(width), Ok(height)) if width > 0 && height > 0 => {
                    Ok(Command::Resize { width, height })
                }
                _ => Err(bad("a width and a height in pixels, above 0")),
            },
            ["fullscreen", switch] => parse_switch(switch)
                .map(Command::Fullscreen)
                .ok_or_else(|| bad("on, off or toggle")),
            ["quit"] => Ok(Command::Quit),
            [first, ..]
                if [
                    "rotation",
                    "animation",
                    "frames",
                    "zoom",
                    "stereo",
                    "size",
                    "name",
                    "body",
                    "person",
                    "limit",
                    "data",
                    "clip",
                    "motion",
                    "markers",
                    "step",
                    "seek",
                    "speed",
                    "wait",
                    "resize",
                    "fullscreen",
                ]
                .contains(first) =>
            {
                Err(bad("the arguments listed in docs/viewer.md"))
            }
            _ => Err(ParseError::Unknown(line.trim().to_string())),
        }
    }
}

fn parse_joint(word: &str) -> Option<Joint> {
    Joint::from_name(word)
}

fn parse_axis(word: &str) -> Option<Axis> {
    Axis::ALL.into_iter().find(|axis| axis.name() == word)
}

impl Switch {
    /// What `flag` becomes.
    pub fn applied_to(self, flag: bool) -> bool {
        match self {
            Switch::On => true,
            Switch::Off => false,
            Switch::Toggle => !flag,
        }
    }
}

fn parse_switch(word: &str) -> Option<Switch> {
    match word {
        "on" => Some(Switch::On),
        "off" => Some(Switch::Off),
        "toggle" => Some(Switch::Toggle),
        _ => None,
    }
}

fn parse_step(word: &str) -> Option<Step> {
    match word {
        "+" => Some(Step::Up),
        "-" => Some(Step::Down),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_documented_example_parses() {
        let cases = [
            ("rotation on", Command::Control(C::Rotation(Switch::On))),
            (
                "rotation faster",
                Command::Control(C::RotationSpeed(Step::Up)),
            ),
            ("animation off", Command::Control(C::Animation(Switch::Off))),
            ("frames more", Command::Control(C::Frames(Step::Up))),
            ("frames fewer", Command::Control(C::Frames(Step::Down))),
            ("zoom in", Command::Control(C::Zoom(Step::Up))),
            (
                "stereo mode anaglyph",
                Command::Control(C::StereoMode(StereoMode::Anaglyph)),
            ),
            (
                "stereo magnitude +",
                Command::Control(C::Magnitude(Step::Up)),
            ),
            ("stereo balance -", Command::Control(C::Balance(Step::Down))),
            (
                "size torso_height 0.9",
                Command::Size {
                    measure: "torso_height".into(),
                    value: 0.9,
                },
            ),
            ("size restore", Command::SizeRestore),
            (
                "body load my body.toml",
                Command::BodyLoad("my body.toml".into()),
            ),
            ("data load data.txt", Command::DataLoad("data.txt".into())),
            (
                "motion load 07_01.bvh",
                Command::MotionLoad("07_01.bvh".into()),
            ),
            ("step -1", Command::StepFrames(-1)),
            (
                "markers load walk 1.trc",
                Command::MarkersLoad("walk 1.trc".into()),
            ),
            ("markers toggle", Command::Markers(Switch::Toggle)),
            ("markers off", Command::Markers(Switch::Off)),
            ("seek 1.5", Command::Seek(1.5)),
            ("speed 0.25", Command::Control(C::Speed(0.25))),
            ("pause", Command::Control(C::Animation(Switch::Off))),
            ("swap-eyes", Command::Control(C::SwapEyes)),
            ("look skin", Command::Look(crate::look::Look::Skin)),
            (
                "look mannequin",
                Command::Look(crate::look::Look::Mannequin),
            ),
            (
                "person load José  Núñez",
                Command::PersonLoad("José Núñez".into()),
            ),
            ("person save", Command::PersonSave(Replace::Never)),
            ("person replace", Command::PersonSave(Replace::Confirmed)),
            (
                "person rename Ann Lee -> Ann Smith",
                Command::PersonRename {
                    old: "Ann Lee".into(),
                    new: "Ann Smith".into(),
                },
            ),
            ("person delete Ann", Command::PersonDelete("Ann".into())),
            (
                "limit l_knee x -150 0",
                Command::Limit {
                    joint: Joint::LKnee,
                    axis: Axis::X,
                    min: -150.0,
                    max: 0.0,
                },
            ),
            (
                "limit l_knee clamped on",
                Command::LimitClamped {
                    joint: Joint::LKnee,
                    clamped: true,
                },
            ),
            ("limit restore", Command::LimitsRestore),
            (
                "limit show r_hip z",
                Command::LimitShow(Some((Joint::RHip, Axis::Z))),
            ),
            ("limit show off", Command::LimitShow(None)),
            ("name Ann  Lee", Command::BodyName("Ann Lee".into())),
            ("wait 30", Command::Wait(30)),
            ("screenshot a.png", Command::Screenshot("a.png".into())),
            (
                "resize 640 360",
                Command::Resize {
                    width: 640,
                    height: 360,
                },
            ),
            ("  stereo   off ", Command::Control(C::Stereo(Switch::Off))),
        ];
        for (line, expected) in cases {
            assert_eq!(Command::parse(line), Ok(expected), "{line}");
        }
    }

    #[test]
    fn bad_values_and_unknown_commands_are_errors_that_name_them() {
        assert_eq!(
            Command::parse("fly away"),
            Err(ParseError::Unknown("fly away".into()))
        );
        for line in [
            "rotation sideways",
            "wait soon",
            "wait -3",
            "size torso_height -1",
            "size torso_height nan",
            "resize 0 10",
            "stereo mode quad-buffer",
            "stereo magnitude ++",
            "screenshot",
            "body load",
            "person load",
            "person rename Ann",
            "person rename -> Bob",
            "person delete",
            "person save now",
            "limit l_knee x 10 -10",
            "limit l_knee x -400 0",
            "limit knee x -10 10",
            "limit l_knee w -10 10",
            "limit l_knee clamped maybe",
            "limit show l_knee",
            "zoom",
            "name",
            "markers",
            "markers load",
            "markers sideways",
        ] {
            let error = Command::parse(line).expect_err(line);
            assert!(
                matches!(error, ParseError::BadArgument { .. }),
                "{line}: {error}"
            );
        }
        let message = Command::parse("stereo mode quad-buffer")
            .expect_err("bad mode")
            .to_string();
        assert!(
            message.contains("quad-buffer") && message.contains("anaglyph"),
            "{message}"
        );
    }
}
