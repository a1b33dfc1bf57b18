//! The body's 33 measures: the seed's 31 (`CBodySize`) and the two its new joints need (where the
//! chest joint splits the torso, how long the toes are); which of them a person sets and how the
//! others follow. A measure is either *set* (stored in the profile) or *derived* by the rule below from
//! the others; setting one re-derives everything that depends on it, so the body never jumps
//! (the seed forgot to update LEG_HEIGHT after its size dialog).

use std::fmt;

/// One of the 33 measures, named as in the seed (lower case).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Measure {
    FootJointSize,
    FootHeight,
    FootWidth,
    Foot,
    UpArmHeight,
    UpArmWidth,
    UpArmJointSize,
    LoArmHeight,
    LoArmWidth,
    LoArmJointSize,
    HandHeight,
    HandWidth,
    Hand,
    FingerSize,
    TorsoWidth,
    TorsoHeight,
    Torso,
    HeadWidth,
    HeadHeight,
    HeadJointSize,
    BaseWidth,
    BaseHeight,
    UpLegHeight,
    UpLegJointSize,
    UpLegWidth,
    LoLegHeight,
    LoLegWidth,
    LoLegJointSize,
    LegHeight,
    TorsoJointSize,
    HandJointSize,
    /// The chest's height: from the chest joint to the torso's top (part of `torso_height`).
    ChestHeight,
    /// The toes' length: from the toe joint to the front of the foot (part of `foot`).
    ToeLength,
}

pub const MEASURE_COUNT: usize = 33;

use Measure as M;

impl Measure {
    pub const ALL: [Measure; MEASURE_COUNT] = [
        M::FootJointSize,
        M::FootHeight,
        M::FootWidth,
        M::Foot,
        M::UpArmHeight,
        M::UpArmWidth,
        M::UpArmJointSize,
        M::LoArmHeight,
        M::LoArmWidth,
        M::LoArmJointSize,
        M::HandHeight,
        M::HandWidth,
        M::Hand,
        M::FingerSize,
        M::TorsoWidth,
        M::TorsoHeight,
        M::Torso,
        M::HeadWidth,
        M::HeadHeight,
        M::HeadJointSize,
        M::BaseWidth,
        M::BaseHeight,
        M::UpLegHeight,
        M::UpLegJointSize,
        M::UpLegWidth,
        M::LoLegHeight,
        M::LoLegWidth,
        M::LoLegJointSize,
        M::LegHeight,
        M::TorsoJointSize,
        M::HandJointSize,
        M::ChestHeight,
        M::ToeLength,
    ];

    /// The measures of the seed's size dialog (Figure 34): always set, never derived.
    pub const DIALOG: [Measure; 14] = [
        M::TorsoHeight,
        M::TorsoWidth,
        M::UpArmHeight,
        M::UpArmWidth,
        M::LoArmHeight,
        M::LoArmWidth,
        M::BaseWidth,
        M::BaseHeight,
        M::UpLegHeight,
        M::UpLegWidth,
        M::LoLegHeight,
        M::LoLegWidth,
        M::HeadHeight,
        M::HeadWidth,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        const NAMES: [&str; MEASURE_COUNT] = [
            "foot_joint_size",
            "foot_height",
            "foot_width",
            "foot",
            "up_arm_height",
            "up_arm_width",
            "up_arm_joint_size",
            "lo_arm_height",
            "lo_arm_width",
            "lo_arm_joint_size",
            "hand_height",
            "hand_width",
            "hand",
            "finger_size",
            "torso_width",
            "torso_height",
            "torso",
            "head_width",
            "head_height",
            "head_joint_size",
            "base_width",
            "base_height",
            "up_leg_height",
            "up_leg_joint_size",
            "up_leg_width",
            "lo_leg_height",
            "lo_leg_width",
            "lo_leg_joint_size",
            "leg_height",
            "torso_joint_size",
            "hand_joint_size",
            "chest_height",
            "toe_length",
        ];
        NAMES[self.index()]
    }

    pub fn from_name(name: &str) -> Option<Measure> {
        Measure::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether a profile may set this measure. LEG_HEIGHT is a sum of others, never set.
    pub fn settable(self) -> bool {
        self != M::LegHeight
    }

    /// The default value of a measure nobody set, from the ones it depends on. `None` for the
    /// dialog's measures, which have no rule.
    fn derive(self, v: &[f32; MEASURE_COUNT]) -> Option<f32> {
        let g = |m: Measure| v[m.index()];
        let t = g(M::TorsoHeight);
        Some(match self {
            // The seed's rules (chapter 4).
            M::FootJointSize => 0.0625 * t,
            M::FootHeight => 2.0 * g(M::FootJointSize),
            M::FootWidth => g(M::LoLegWidth),
            M::Foot => 2.0 * g(M::FootWidth),
            M::UpLegJointSize => 0.125 * t,
            M::LoLegJointSize => g(M::UpLegJointSize),
            M::LegHeight => {
                g(M::UpLegHeight)
                    + g(M::LoLegHeight)
                    + g(M::FootHeight)
                    + 2.0 * (g(M::FootJointSize) + g(M::UpLegJointSize) + g(M::LoLegJointSize))
            }
            M::Torso => g(M::TorsoWidth) / 3.0,
            // Ours, where the seed leaves the value open (documented in docs/ARCHITECTURE.md).
            M::UpArmJointSize => g(M::UpArmWidth) / 2.0,
            M::LoArmJointSize => g(M::LoArmWidth) / 2.0,
            M::HandJointSize => 0.0625 * t,
            M::HandWidth => g(M::LoArmWidth),
            M::HandHeight => 0.3 * g(M::LoArmHeight),
            M::FingerSize => 0.2 * g(M::LoArmHeight),
            M::Hand => g(M::HandHeight) + g(M::FingerSize),
            M::HeadJointSize => 0.0625 * t,
            M::TorsoJointSize => 0.0625 * t,
            // The thorax is about 60 % of the trunk from waist to shoulders, the lumbar spine the
            // rest; the toes (ball of the foot forward) about 30 % of the foot's length.
            M::ChestHeight => 0.6 * t,
            M::ToeLength => 0.3 * g(M::Foot),
            _ => return None,
        })
    }
}

/// Derived measures in an order where each comes after everything its rule reads.
const DERIVATION_ORDER: [Measure; 19] = [
    M::FootJointSize,
    M::FootHeight,
    M::FootWidth,
    M::Foot,
    M::UpLegJointSize,
    M::LoLegJointSize,
    M::LegHeight,
    M::Torso,
    M::UpArmJointSize,
    M::LoArmJointSize,
    M::HandJointSize,
    M::HandWidth,
    M::HandHeight,
    M::FingerSize,
    M::Hand,
    M::HeadJointSize,
    M::TorsoJointSize,
    M::ChestHeight,
    M::ToeLength,
];

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// All 33 measures of one person, with a record of which were set.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySize {
    values: [f32; MEASURE_COUNT],
    set: [bool; MEASURE_COUNT],
}

/// `value` to three significant digits, rounded toward the inside of a range by `round`.
fn rounded(value: f32, round: fn(f32) -> f32) -> String {
    let decimals = (2 - value.abs().log10().floor() as i32).max(0);
    let scale = 10f32.powi(decimals);
    format!("{:.*}", decimals as usize, round(value * scale) / scale)
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SizeError {
    #[error("{0} is always derived from the other leg measures and cannot be set")]
    NotSettable(Measure),
    #[error("{measure} must be a finite number greater than 0, got {value}")]
    NotPositive { measure: Measure, value: f32 },
}

impl Default for BodySize {
    /// The seed's size dialog defaults (Figure 34), model units; the head width is the
    /// dialog's 0.279.
    fn default() -> Self {
        let mut size = BodySize {
            values: [0.0; MEASURE_COUNT],
            set: [false; MEASURE_COUNT],
        };
        for (measure, value) in [
            (M::TorsoHeight, 0.8),
            (M::TorsoWidth, 0.6),
            (M::UpArmHeight, 0.4),
            (M::UpArmWidth, 0.15),
            (M::LoArmHeight, 0.4),
            (M::LoArmWidth, 0.15),
            (M::BaseWidth, 0.6),
            (M::BaseHeight, 0.2),
            (M::UpLegHeight, 0.48),
            (M::UpLegWidth, 0.2),
            (M::LoLegHeight, 0.436364),
            (M::LoLegWidth, 0.2),
            (M::HeadHeight, 0.3),
            (M::HeadWidth, 0.279),
        ] {
            size.values[measure.index()] = value;
            size.set[measure.index()] = true;
        }
        size.rederive();
        size
    }
}

impl BodySize {
    pub fn get(&self, measure: Measure) -> f32 {
        self.values[measure.index()]
    }

    pub fn is_set(&self, measure: Measure) -> bool {
        self.set[measure.index()]
    }

    /// Sets a measure and re-derives every measure that was not set.
    pub fn set(&mut self, measure: Measure, value: f32) -> Result<(), SizeError> {
        if !measure.settable() {
            return Err(SizeError::NotSettable(measure));
        }
        if !(value.is_finite() && value > 0.0) {
            return Err(SizeError::NotPositive { measure, value });
        }
        self.values[measure.index()] = value;
        self.set[measure.index()] = true;
        self.rederive();
        Ok(())
    }

    /// Proportions a person can have: every measure within a factor of the torso height.
    pub fn check_plausible(&self) -> Result<(), String> {
        let torso = self.get(Measure::TorsoHeight);
        for measure in Measure::ALL {
            let value = self.get(measure);
            if !(value >= torso / 40.0 && value <= torso * 4.0) {
                return Err(format!(
                    "{measure} = {value} is implausible next to torso_height = {torso}: expected between {} and {}",
                    torso / 40.0,
                    torso * 4.0
                ));
            }
        }
        // The new joints split a segment: each part must keep some of it.
        for (part, whole) in [
            (Measure::ChestHeight, Measure::TorsoHeight),
            (Measure::ToeLength, Measure::Foot),
        ] {
            let (part_value, whole_value) = (self.get(part), self.get(whole));
            if part_value >= whole_value {
                return Err(format!(
                    "{part} = {part_value} must be less than {whole} = {whole_value}"
                ));
            }
        }
        Ok(())
    }

    /// This size with `measure` set to `value`, if the result is plausible; otherwise an error
    /// naming `measure` and the range it may take with the other measures as they are (the
    /// measures derived from it follow it, and may be what goes out of bounds).
    pub fn with_value(&self, measure: Measure, value: f32) -> Result<BodySize, String> {
        let mut changed = self.clone();
        changed.set(measure, value).map_err(|e| e.to_string())?;
        let Err(problem) = changed.check_plausible() else {
            return Ok(changed);
        };
        Err(match self.plausible_range(measure) {
            Some((low, high)) => format!(
                "{measure} = {value} is out of range: with the other measures as they are it \
                 may be from {} to {}",
                rounded(low, f32::ceil),
                rounded(high, f32::floor)
            ),
            None => problem,
        })
    }

    /// The values `measure` may take with the others as they are, if its current one is
    /// plausible: the plausible values form one interval around it, whose ends are found by
    /// bisection (in ratios, since the bounds are factors).
    pub fn plausible_range(&self, measure: Measure) -> Option<(f32, f32)> {
        self.check_plausible().ok()?;
        let current = self.get(measure).ln();
        let plausible = |log: f32| {
            let mut size = self.clone();
            size.set(measure, log.exp()).is_ok() && size.check_plausible().is_ok()
        };
        let edge = |mut inside: f32, mut outside: f32| {
            if plausible(outside) {
                return outside;
            }
            for _ in 0..48 {
                let middle = 0.5 * (inside + outside);
                if plausible(middle) {
                    inside = middle;
                } else {
                    outside = middle;
                }
            }
            inside
        };
        let (far_low, far_high) = (1e-6_f32.ln(), 1e6_f32.ln());
        Some((edge(current, far_low).exp(), edge(current, far_high).exp()))
    }

    /// Lets a measure follow its rule again. The dialog's measures keep their value.
    pub fn unset(&mut self, measure: Measure) {
        if !Measure::DIALOG.contains(&measure) {
            self.set[measure.index()] = false;
            self.rederive();
        }
    }

    /// The measures that were set, in the seed's order.
    pub fn set_measures(&self) -> impl Iterator<Item = (Measure, f32)> + '_ {
        Measure::ALL
            .into_iter()
            .filter(|m| self.is_set(*m))
            .map(|m| (m, self.get(m)))
    }

    fn rederive(&mut self) {
        for measure in DERIVATION_ORDER {
            if !self.set[measure.index()] {
                if let Some(value) = measure.derive(&self.values) {
                    self.values[measure.index()] = value;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_change_out_of_range_names_the_changed_measure_and_its_range() {
        let size = BodySize::default();
        let error = size.with_value(M::TorsoHeight, 50.0).unwrap_err();
        assert!(
            error.starts_with("torso_height = 50 is out of range:") && error.contains("from 0."),
            "{error}"
        );
        let (low, high) = size.plausible_range(M::TorsoHeight).unwrap();
        assert!(low < 0.8 && 0.8 < high, "{low} {high}");
        for (value, plausible) in [
            (low * 1.001, true),
            (high * 0.999, true),
            (low * 0.99, false),
            (high * 1.01, false),
        ] {
            assert_eq!(
                size.with_value(M::TorsoHeight, value).is_ok(),
                plausible,
                "{value}"
            );
        }
        assert_eq!(size.with_value(M::Foot, 0.3).unwrap().get(M::Foot), 0.3);
    }

    #[test]
    fn defaults_follow_the_seed() {
        let size = BodySize::default();
        assert_eq!(size.get(M::TorsoHeight), 0.8);
        assert_eq!(size.get(M::FootJointSize), 0.05);
        assert_eq!(size.get(M::FootHeight), 0.1);
        assert_eq!(size.get(M::FootWidth), 0.2);
        assert_eq!(size.get(M::Foot), 0.4);
        assert_eq!(size.get(M::UpLegJointSize), 0.1);
        assert_eq!(size.get(M::Torso), 0.2);
        let leg = 0.48 + 0.436364 + 0.1 + 2.0 * (0.05 + 0.1 + 0.1);
        assert!((size.get(M::LegHeight) - leg).abs() < 1e-6);
        assert_eq!(size.set_measures().count(), 14);
    }

    #[test]
    fn every_derived_measure_has_a_rule_and_every_rule_is_ordered() {
        for measure in Measure::ALL {
            let dialog = Measure::DIALOG.contains(&measure);
            let has_rule = measure.derive(&[1.0; MEASURE_COUNT]).is_some();
            assert_eq!(has_rule, !dialog, "{measure}");
            assert_eq!(DERIVATION_ORDER.contains(&measure), has_rule, "{measure}");
        }
    }

    #[test]
    fn changing_a_measure_rederives_its_dependants() {
        let mut size = BodySize::default();
        size.set(M::UpLegHeight, 0.6).unwrap();
        let leg = 0.6 + 0.436364 + 0.1 + 2.0 * (0.05 + 0.1 + 0.1);
        assert!((size.get(M::LegHeight) - leg).abs() < 1e-6);
        size.set(M::TorsoHeight, 1.6).unwrap();
        assert_eq!(size.get(M::FootJointSize), 0.1);
        assert_eq!(size.get(M::FootHeight), 0.2);
        assert_eq!(size.get(M::UpLegJointSize), 0.2);
        assert!(size.get(M::LegHeight) > leg);
    }

    #[test]
    fn a_set_measure_stops_following_its_rule_until_unset() {
        let mut size = BodySize::default();
        size.set(M::FootJointSize, 0.07).unwrap();
        size.set(M::TorsoHeight, 1.6).unwrap();
        assert_eq!(size.get(M::FootJointSize), 0.07);
        assert_eq!(size.get(M::FootHeight), 0.14);
        size.unset(M::FootJointSize);
        assert_eq!(size.get(M::FootJointSize), 0.1);
    }

    #[test]
    fn bad_values_are_refused() {
        let mut size = BodySize::default();
        assert!(size.set(M::LegHeight, 1.0).is_err());
        assert!(size.set(M::Foot, f32::NAN).is_err());
        assert!(size.set(M::Foot, -1.0).is_err());
        assert!(size.set(M::Foot, 0.0).is_err());
        assert_eq!(size, BodySize::default());
    }

    #[test]
    fn names_round_trip() {
        for m in Measure::ALL {
            assert_eq!(Measure::from_name(m.name()), Some(m));
        }
    }
}
