//! A named person: sizes and joint limits, saved as TOML.
//!
//! ```toml
//! name = "Human Model"
//!
//! [size]              # the measures that were set; the rest follow their rules
//! torso_height = 0.8
//!
//! [limits.l_hip]      # degrees, [min, max] per axis; any axis may be left out
//! x = [-120.0, 30.0]
//! clamped = false     # true: a hard bound; false: violations are only reported
//! ```

use crate::limits::{JointLimits, Range};
use crate::size::{BodySize, Measure};
use crate::skeleton::{Axis, Joint};
use crate::source::{line_column, name_list};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pub name: String,
    pub size: BodySize,
    pub limits: JointLimits,
}

#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    #[error(transparent)]
    Input(#[from] crate::source::InputError),
    #[error("{path}: {message}")]
    Syntax { path: PathBuf, message: String },
    #[error("{path}:{line}:{column}: {message}")]
    Invalid {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{path}: {message}")]
    Implausible { path: PathBuf, message: String },
    #[error("name {name:?}: {message}")]
    Name { name: String, message: String },
    #[error("stature must be a number of metres between 0.5 and 2.7, got {0}")]
    Stature(f32),
}

/// Segment lengths as fractions of stature (Drillis & Contini, tabulated in Winter,
/// *Biomechanics and Motor Control of Human Movement*).
mod drillis_contini {
    pub const UPPER_ARM: f32 = 0.186;
    pub const FOREARM: f32 = 0.146;
    pub const HAND: f32 = 0.108;
    pub const THIGH: f32 = 0.245;
    pub const SHANK: f32 = 0.246;
    pub const FOOT_LENGTH: f32 = 0.152;
    pub const FOOT_WIDTH: f32 = 0.055;
    pub const ANKLE_HEIGHT: f32 = 0.039;
    pub const SHOULDER_HEIGHT: f32 = 0.818;
    pub const SHOULDER_WIDTH: f32 = 0.259;
    pub const HIP_WIDTH: f32 = 0.191;
    pub const HEAD_WIDTH: f32 = 0.087;
}

impl Default for Profile {
    fn default() -> Self {
        Profile {
            name: "Human Model".into(),
            size: BodySize::default(),
            limits: JointLimits::default(),
        }
    }
}

impl Profile {
    /// A person of the given stature in metres, segment lengths from the Drillis–Contini
    /// fractions. Joint radii, widths and depths (which the table does not give) are our own
    /// plausible fractions of stature.
    pub fn from_stature(stature: f32, name: &str) -> Result<Profile, ProfileError> {
        if !(stature.is_finite() && (0.5..=2.7).contains(&stature)) {
            return Err(ProfileError::Stature(stature));
        }
        check_name(name).map_err(|message| ProfileError::Name {
            name: name.to_string(),
            message,
        })?;
        use drillis_contini as dc;
        let h = stature;
        let up_arm_joint = 0.025 * h;
        let lo_arm_joint = 0.02 * h;
        let hand_joint = 0.015 * h;
        let leg_joint = 0.03 * h;
        let foot_joint = dc::ANKLE_HEIGHT * h / 3.0; // the ankle sphere + a foot twice its radius
        let torso_joint = 0.02 * h;
        let head_joint = 0.02 * h;
        let base_height = 0.06 * h;
        let hand = dc::HAND * h;
        let values = [
            (Measure::FootJointSize, foot_joint),
            (Measure::FootHeight, 2.0 * foot_joint),
            (Measure::FootWidth, dc::FOOT_WIDTH * h),
            (Measure::Foot, dc::FOOT_LENGTH * h),
            (Measure::UpArmJointSize, up_arm_joint),
            (
                Measure::UpArmHeight,
                dc::UPPER_ARM * h - up_arm_joint - lo_arm_joint,
            ),
            (Measure::UpArmWidth, 0.05 * h),
            (Measure::LoArmJointSize, lo_arm_joint),
            (
                Measure::LoArmHeight,
                dc::FOREARM * h - lo_arm_joint - hand_joint,
            ),
            (Measure::LoArmWidth, 0.04 * h),
            (Measure::HandJointSize, hand_joint),
            (Measure::HandHeight, 0.6 * hand),
            (Measure::FingerSize, 0.4 * hand),
            (Measure::Hand, hand),
            (Measure::HandWidth, 0.05 * h),
            (Measure::TorsoJointSize, torso_joint),
            // Shoulder joints sit the shoulder width apart.
            (
                Measure::TorsoWidth,
                dc::SHOULDER_WIDTH * h - 2.0 * up_arm_joint,
            ),
            // Hip centre (at hip height) up to the shoulder joint spans the trunk.
            (
                Measure::TorsoHeight,
                (dc::SHOULDER_HEIGHT - (dc::ANKLE_HEIGHT + dc::SHANK + dc::THIGH)) * h
                    - leg_joint
                    - base_height
                    - 2.0 * torso_joint
                    + up_arm_joint,
            ),
            (Measure::Torso, 0.11 * h),
            (Measure::BaseWidth, dc::HIP_WIDTH * h),
            (Measure::BaseHeight, base_height),
            (Measure::UpLegJointSize, leg_joint),
            (Measure::UpLegHeight, dc::THIGH * h - 2.0 * leg_joint),
            (Measure::UpLegWidth, 0.09 * h),
            (Measure::LoLegJointSize, leg_joint),
            (Measure::LoLegHeight, dc::SHANK * h - leg_joint - foot_joint),
            (Measure::LoLegWidth, 0.06 * h),
            (Measure::HeadJointSize, head_joint),
            // The rest of the stature above the top of the torso.
            (
                Measure::HeadHeight,
                (1.0 - dc::SHOULDER_HEIGHT) * h - up_arm_joint - 2.0 * head_joint,
            ),
            (Measure::HeadWidth, dc::HEAD_WIDTH * h),
        ];
        let mut size = BodySize::default();
        for (measure, value) in values {
            // To 0.1 mm: the profile then prints `0.09`, as a person writes it, not the f32
            // noise of the fractions (`0.089999996`).
            let value = (value * 1e4).round() / 1e4;
            size.set(measure, value)
                .map_err(|e| ProfileError::Implausible {
                    path: PathBuf::from("<from stature>"),
                    message: e.to_string(),
                })?;
        }
        Ok(Profile {
            name: name.to_string(),
            size,
            limits: JointLimits::default(),
        })
    }

    pub fn load(path: &Path) -> Result<Profile, ProfileError> {
        Profile::parse(&crate::source::read_text(path)?, path)
    }

    /// Parses profile TOML; `path` names the source in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Profile, ProfileError> {
        let file: ProfileFile = toml::from_str(text).map_err(|e| ProfileError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let invalid = |span: std::ops::Range<usize>, message: String| {
            let (line, column) = line_column(text, span.start);
            ProfileError::Invalid {
                path: path.to_path_buf(),
                line,
                column,
                message,
            }
        };
        let name = file.name.unwrap_or_else(|| Profile::default().name);
        let mut size = BodySize::default();
        for (key, value) in &file.size {
            let measure = Measure::from_name(key.get_ref()).ok_or_else(|| {
                invalid(
                    key.span(),
                    format!(
                        "unknown measure `{}`; expected one of: {}",
                        key.get_ref(),
                        name_list(&settable_measures(), |m| m.name())
                    ),
                )
            })?;
            size.set(measure, *value.get_ref())
                .map_err(|e| invalid(value.span(), e.to_string()))?;
        }
        let mut limits = JointLimits::default();
        for (key, limit) in &file.limits {
            let joint = Joint::from_name(key.get_ref()).ok_or_else(|| {
                invalid(
                    key.span(),
                    format!(
                        "unknown joint `{}`; expected one of: {}",
                        key.get_ref(),
                        name_list(&Joint::ALL, |j| j.name())
                    ),
                )
            })?;
            let target = limits.get_mut(joint);
            for (axis, range) in [
                (Axis::X, &limit.x),
                (Axis::Y, &limit.y),
                (Axis::Z, &limit.z),
            ] {
                if let Some(range) = range {
                    let [min, max] = *range.get_ref();
                    if !(min.is_finite()
                        && max.is_finite()
                        && min <= max
                        && min >= -360.0
                        && max <= 360.0)
                    {
                        return Err(invalid(
                            range.span(),
                            format!("{} {}: expected [min, max] with finite -360 <= min <= max <= 360, got [{min}, {max}]", joint.name(), axis.name()),
                        ));
                    }
                    target.axes[axis.index()] = Range::new(min, max);
                }
            }
            if let Some(clamped) = limit.clamped {
                target.clamped = clamped;
            }
        }
        let profile = Profile { name, size, limits };
        profile
            .check_plausible()
            .map_err(|message| ProfileError::Implausible {
                path: path.to_path_buf(),
                message,
            })?;
        Ok(profile)
    }

    /// A name ([`check_name`]) and plausible proportions ([`BodySize::check_plausible`]).
    pub fn check_plausible(&self) -> Result<(), String> {
        check_name(&self.name).map_err(|message| format!("name {:?}: {message}", self.name))?;
        self.size.check_plausible()
    }

    pub fn to_toml(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "# Mannequin body profile. Measures not listed follow the seed's rules."
        );
        let _ = writeln!(out, "name = {}", toml::Value::String(self.name.clone()));
        let _ = writeln!(out, "\n[size]");
        for (measure, value) in self.size.set_measures() {
            let _ = writeln!(out, "{} = {value:?}", measure.name());
        }
        for joint in Joint::ALL {
            let limit = self.limits.get(joint);
            let _ = writeln!(out, "\n[limits.{}]", joint.name());
            for axis in Axis::ALL {
                let range = limit.range(axis);
                let _ = writeln!(out, "{} = [{:?}, {:?}]", axis.name(), range.min, range.max);
            }
            let _ = writeln!(out, "clamped = {}", limit.clamped);
        }
        out
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProfileFile {
    name: Option<String>,
    #[serde(default)]
    size: BTreeMap<Spanned<String>, Spanned<f32>>,
    #[serde(default)]
    limits: BTreeMap<Spanned<String>, LimitFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitFile {
    x: Option<Spanned<[f32; 2]>>,
    y: Option<Spanned<[f32; 2]>>,
    z: Option<Spanned<[f32; 2]>>,
    clamped: Option<bool>,
}

/// Most characters a person's name may have.
pub const MAX_NAME_CHARS: usize = 100;

/// A name is what a person is called: some visible text, not too long for a menu bar.
pub fn check_name(name: &str) -> Result<(), String> {
    if name.trim().is_empty() {
        return Err("expected a name, not blank".into());
    }
    let count = name.chars().count();
    if count > MAX_NAME_CHARS {
        return Err(format!(
            "{count} characters; expected at most {MAX_NAME_CHARS}"
        ));
    }
    Ok(())
}

fn settable_measures() -> Vec<Measure> {
    Measure::ALL.into_iter().filter(|m| m.settable()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Body;

    fn parse(text: &str) -> Result<Profile, ProfileError> {
        Profile::parse(text, Path::new("person.toml"))
    }

    #[test]
    fn default_round_trips_through_toml() {
        let profile = Profile::default();
        assert_eq!(parse(&profile.to_toml()).unwrap(), profile);
    }

    #[test]
    fn stature_profile_round_trips_and_stands_at_its_stature() {
        let profile = Profile::from_stature(1.75, "Alex").unwrap();
        let reloaded = parse(&profile.to_toml()).unwrap();
        assert_eq!(reloaded, profile);
        let height = Body::new(profile.size.clone()).standing_height();
        assert!((height - 1.75).abs() < 0.0175, "standing height {height}");
    }

    #[test]
    fn clamped_limits_round_trip_through_toml() {
        let mut profile = Profile::from_stature(1.6, "Sam").unwrap();
        profile.limits.get_mut(Joint::LKnee).clamped = true;
        assert_eq!(parse(&profile.to_toml()).unwrap(), profile);
    }

    #[test]
    fn errors_name_the_line_and_what_was_expected() {
        let error = parse("name = \"x\"\n[size]\ntorso_hieght = 0.8\n")
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("person.toml:3:1: unknown measure `torso_hieght`"),
            "{error}"
        );
        let error = parse("[size]\n\nfoot = -0.3\n").unwrap_err().to_string();
        assert!(
            error.starts_with("person.toml:3:8:") && error.contains("greater than 0"),
            "{error}"
        );
        let error = parse("[size]\nfoot = nan\n").unwrap_err().to_string();
        assert!(error.contains("person.toml:2:8:"), "{error}");
        let error = parse("[limits.l_knee]\nx = [10.0, -5.0]\n")
            .unwrap_err()
            .to_string();
        assert!(error.starts_with("person.toml:2:5: l_knee x"), "{error}");
        let error = parse("[size]\nfoot = 12.0\n").unwrap_err().to_string();
        assert!(error.contains("implausible"), "{error}");
        let error = parse("[size\n").unwrap_err().to_string();
        assert!(error.contains("line 1"), "{error}");
        assert!(parse("nmae = \"x\"\n").is_err());
    }

    #[test]
    fn limits_in_the_profile_override_defaults() {
        let profile = parse("[limits.l_hip]\nx = [-100.0, 40.0]\nclamped = true\n").unwrap();
        let hip = profile.limits.get(Joint::LHip);
        assert_eq!(hip.range(Axis::X), Range::new(-100.0, 40.0));
        assert!(hip.clamped);
        assert_eq!(
            hip.range(Axis::Z),
            JointLimits::default().get(Joint::LHip).range(Axis::Z)
        );
    }

    #[test]
    fn stature_profiles_print_measures_as_people_write_them() {
        let text = Profile::from_stature(1.8, "Alex").unwrap().to_toml();
        assert!(text.contains("up_arm_width = 0.09\n"), "{text}");
        assert!(text.contains("foot = 0.2736\n"), "{text}");
        for line in text.lines().filter(|l| l.contains(" = 0.")) {
            let decimals = line.rsplit('.').next().unwrap_or_default();
            assert!(decimals.len() <= 4, "more than 0.1 mm: {line}");
        }
    }

    #[test]
    fn every_profile_from_stature_is_one_the_checker_accepts() {
        let long = "n".repeat(MAX_NAME_CHARS);
        for name in ["Alex", " x ", "quote \" and \\ and\nnewline", long.as_str()] {
            for step in 0..=22 {
                let stature = 0.5 + 0.1 * step as f32;
                let profile = Profile::from_stature(stature.min(2.7), name).unwrap();
                assert_eq!(
                    parse(&profile.to_toml()).unwrap(),
                    profile,
                    "{stature} {name}"
                );
            }
        }
        let too_long = "n".repeat(MAX_NAME_CHARS + 1);
        for name in ["", "   ", too_long.as_str()] {
            let error = Profile::from_stature(1.8, name).unwrap_err().to_string();
            assert!(error.starts_with("name \""), "{error}");
            assert!(error.contains("expected"), "{error}");
        }
    }

    #[test]
    fn stature_out_of_range_is_refused() {
        assert!(Profile::from_stature(0.1, "x").is_err());
        assert!(Profile::from_stature(f32::NAN, "x").is_err());
    }
}
