//! Our clip file format (TOML). Angles are named by joint (`neck`, `waist`, `l_hip`, …) or
//! `base` for the root, in degrees, any of x, y, z; a part not named in a key is at 0.
//!
//! ```toml
//! name = "limp"
//! repeat = "loop"          # or "once"; a loop's last key closes the cycle
//! frame_rate = 120         # optional: the rate a capture was recorded at
//! ground = "contact"       # or "capture": the root's height as recorded (optional)
//!
//! [[key]]
//! time = 0.0               # seconds
//! translation = { z = 0.1 } # the base's displacement from its rest place (optional)
//! l_hip = { x = -30.0 }
//! r_shoulder = { x = -40.0, z = -5.0 }
//! ```

use crate::clip::{Clip, Keyframe, Repeat};
use body::source::{line_column, name_list};
use body::{Axis, Ground, Joint, Part, Pose};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Debug, thiserror::Error)]
pub enum ClipError {
    #[error(transparent)]
    Input(#[from] body::InputError),
    #[error("{path}: {message}")]
    Syntax { path: PathBuf, message: String },
    #[error("{path}:{line}:{column}: {message}")]
    Invalid {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
}

/// The name a part's rotation has in a clip file: its joint's, or `base` for the root.
pub fn articulation_name(part: Part) -> &'static str {
    part.joint().map_or("base", Joint::name)
}

fn part_for_name(name: &str) -> Option<Part> {
    Part::ALL
        .into_iter()
        .find(|p| articulation_name(*p) == name)
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ClipFile {
    name: Option<String>,
    repeat: Option<Spanned<String>>,
    frame_rate: Option<Spanned<i64>>,
    ground: Option<Spanned<String>>,
    #[serde(default)]
    key: Vec<BTreeMap<Spanned<String>, Spanned<toml::Value>>>,
}

impl Clip {
    pub fn load(path: &Path) -> Result<Clip, ClipError> {
        Clip::parse_toml(&body::read_text(path)?, path)
    }

    pub fn parse_toml(text: &str, path: &Path) -> Result<Clip, ClipError> {
        let file: ClipFile = toml::from_str(text).map_err(|e| ClipError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let invalid = |span: std::ops::Range<usize>, message: String| {
            let (line, column) = line_column(text, span.start);
            ClipError::Invalid {
                path: path.to_path_buf(),
                line,
                column,
                message,
            }
        };
        let repeat = match &file.repeat {
            None => Repeat::Loop,
            Some(r) => match r.get_ref().as_str() {
                "loop" => Repeat::Loop,
                "once" => Repeat::Once,
                other => {
                    return Err(invalid(
                        r.span(),
                        format!("repeat: expected \"loop\" or \"once\", found \"{other}\""),
                    ))
                }
            },
        };
        let frame_rate = match &file.frame_rate {
            None => None,
            Some(rate) => Some(
                u32::try_from(*rate.get_ref())
                    .ok()
                    .filter(|r| (1..=100_000).contains(r))
                    .ok_or_else(|| {
                        invalid(
                            rate.span(),
                            format!(
                                "frame_rate: expected whole frames per second from 1 to 100000, found {}",
                                rate.get_ref()
                            ),
                        )
                    })?,
            ),
        };
        let ground = match &file.ground {
            None => Ground::Contact,
            Some(g) => match g.get_ref().as_str() {
                "contact" => Ground::Contact,
                "capture" => Ground::Capture,
                other => {
                    return Err(invalid(
                        g.span(),
                        format!("ground: expected \"contact\" or \"capture\", found \"{other}\""),
                    ))
                }
            },
        };
        let mut keys: Vec<Keyframe> = Vec::with_capacity(file.key.len());
        let mut previous_time_span = None;
        for table in &file.key {
            let mut time = None;
            let mut pose = Pose::default();
            for (name, value) in table {
                if name.get_ref() == "time" {
                    let t = finite_number(value.get_ref()).ok_or_else(|| {
                        invalid(
                            value.span(),
                            "time: expected a finite number of seconds".into(),
                        )
                    })?;
                    time = Some((t, value.span()));
                    continue;
                }
                if name.get_ref() == "translation" {
                    pose.translation = axis_values(value.get_ref(), "distance")
                        .map_err(|m| invalid(value.span(), format!("translation: {m}")))?;
                    continue;
                }
                let part = part_for_name(name.get_ref()).ok_or_else(|| {
                    invalid(
                        name.span(),
                        format!(
                            "unknown joint `{}`; expected `time`, `translation`, `base` or one of: {}",
                            name.get_ref(),
                            name_list(&Joint::ALL, |j| j.name())
                        ),
                    )
                })?;
                pose.rotations[part.index()] =
                    axis_values(value.get_ref(), "degrees").map_err(|message| {
                        invalid(value.span(), format!("{}: {message}", name.get_ref()))
                    })?;
            }
            let (time, span) = match time {
                Some(t) => t,
                None => {
                    let at = table.keys().next().map_or(0..0, |k| k.span());
                    return Err(invalid(at, "a [[key]] needs `time = SECONDS`".into()));
                }
            };
            if let (Some(last), Some(_)) = (keys.last(), &previous_time_span) {
                if time <= last.time {
                    return Err(invalid(
                        span,
                        format!(
                            "time {time} must be later than the previous key's {}",
                            last.time
                        ),
                    ));
                }
            }
            previous_time_span = Some(span);
            keys.push(Keyframe { time, pose });
        }
        let needed = if repeat == Repeat::Loop { 2 } else { 1 };
        if keys.len() < needed {
            return Err(ClipError::Syntax {
                path: path.to_path_buf(),
                message: format!(
                    "expected at least {needed} [[key]] tables for repeat = \"{}\", found {}",
                    repeat_name(repeat),
                    keys.len()
                ),
            });
        }
        Ok(Clip {
            name: file.name.unwrap_or_else(|| "clip".into()),
            repeat,
            keys,
            frame_rate,
            ground,
        })
    }

    pub fn to_toml(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "name = {}", toml::Value::String(self.name.clone()));
        let _ = writeln!(out, "repeat = \"{}\"", repeat_name(self.repeat));
        if let Some(rate) = self.frame_rate {
            let _ = writeln!(out, "frame_rate = {rate}");
        }
        if self.ground == Ground::Capture {
            let _ = writeln!(out, "ground = \"capture\"");
        }
        for key in &self.keys {
            let _ = writeln!(out, "\n[[key]]\ntime = {:?}", key.time);
            let named = std::iter::once(("translation", key.pose.translation)).chain(
                Part::TOP_DOWN
                    .iter()
                    .map(|p| (articulation_name(*p), key.pose.rotations[p.index()])),
            );
            for (name, values) in named {
                let axes: Vec<String> = Axis::ALL
                    .iter()
                    .filter(|a| values[a.index()] != 0.0)
                    .map(|a| format!("{} = {:?}", a.name(), values[a.index()]))
                    .collect();
                if !axes.is_empty() {
                    let _ = writeln!(out, "{name} = {{ {} }}", axes.join(", "));
                }
            }
        }
        out
    }
}

fn repeat_name(repeat: Repeat) -> &'static str {
    match repeat {
        Repeat::Loop => "loop",
        Repeat::Once => "once",
    }
}

fn finite_number(value: &toml::Value) -> Option<f32> {
    let number = match value {
        toml::Value::Float(f) => *f as f32,
        toml::Value::Integer(i) => *i as f32,
        _ => return None,
    };
    number.is_finite().then_some(number)
}

/// `{ x = …, y = …, z = … }`, any axis left out at 0; `unit` names what the numbers are.
fn axis_values(value: &toml::Value, unit: &str) -> Result<glam::Vec3, String> {
    let table = value
        .as_table()
        .ok_or("expected a table like { x = 10.0, y = 0.0, z = 0.0 }")?;
    let mut angles = glam::Vec3::ZERO;
    for (axis_name, angle) in table {
        let axis = Axis::ALL
            .into_iter()
            .find(|a| a.name() == axis_name)
            .ok_or_else(|| format!("unknown axis `{axis_name}`; expected x, y or z"))?;
        angles[axis.index()] = finite_number(angle).ok_or_else(|| {
            format!("{axis_name}: expected a finite number ({unit}), found {angle}")
        })?;
    }
    Ok(angles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed_data::SeedWalk;

    fn parse(text: &str) -> Result<Clip, ClipError> {
        Clip::parse_toml(text, Path::new("clip.toml"))
    }

    #[test]
    fn seed_walk_round_trips_through_toml() {
        let clip = SeedWalk::builtin().to_clip("seed walk");
        assert_eq!(parse(&clip.to_toml()).unwrap(), clip);
    }

    #[test]
    fn all_three_axes_and_asymmetric_keys_survive() {
        let mut clip = SeedWalk::builtin().to_clip("limp");
        for (i, key) in clip.keys.iter_mut().enumerate() {
            key.pose.set_angle(Part::RLowerLeg, Axis::Y, i as f32 * 1.5);
            key.pose.set_angle(Part::Torso, Axis::Z, -(i as f32));
        }
        let parsed = parse(&clip.to_toml()).unwrap();
        assert_eq!(parsed, clip);
        assert_eq!(parsed.keys.len(), 9);
    }

    #[test]
    fn errors_name_line_and_expectation() {
        let e = parse("[[key]]\ntime = 0.0\nl_hpi = { x = 1.0 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("clip.toml:3:1: unknown joint `l_hpi`"), "{e}");
        let e = parse("[[key]]\ntime = 0.0\nl_hip = { w = 1.0 }\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("clip.toml:3:9: l_hip: unknown axis `w`"),
            "{e}"
        );
        let e = parse("[[key]]\ntime = 0.0\nl_hip = { x = nan }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("clip.toml:3:9") && e.contains("finite"), "{e}");
        let e = parse("[[key]]\ntime = 1.0\n[[key]]\ntime = 0.5\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("clip.toml:4:8: time 0.5 must be later"),
            "{e}"
        );
        let e = parse("repeat = \"twice\"\n").unwrap_err().to_string();
        assert!(e.starts_with("clip.toml:1:10: repeat"), "{e}");
        let e = parse("[[key]]\ntime = 0.0\n").unwrap_err().to_string();
        assert!(e.contains("at least 2"), "{e}");
        let e = parse("[[key]]\nl_hip = { x = 1.0 }\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("clip.toml:2:1") && e.contains("needs `time"),
            "{e}"
        );
        let e = parse("name = 3\n").unwrap_err().to_string();
        assert!(e.contains("line 1"), "{e}");
    }
}
