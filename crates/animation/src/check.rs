//! Checking a clip against a person's joint limits. Clips interpolate linearly, so every
//! extreme of a joint lies on a key: checking the keys checks every frame.

use crate::clip::Clip;
use body::{Axis, Joint, JointLimits};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitMode {
    /// No checking.
    Off,
    /// Violations are reported; the clip plays.
    Warn,
    /// Any violation is an error.
    Strict,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    pub joint: Joint,
    pub axis: Axis,
    pub key: usize,
    pub time: f32,
    pub value: f32,
    /// The bound that was passed.
    pub limit: f32,
    /// The person's limit is a hard bound: the pose is held at it when played.
    pub clamped: bool,
}

impl Violation {
    /// One line naming the joint, axis, key, frame, value and limit.
    pub fn describe(&self, frames_per_second: u32) -> String {
        let frame = (f64::from(self.time) * f64::from(frames_per_second)).round();
        let side = if self.value > self.limit {
            "above its maximum"
        } else {
            "below its minimum"
        };
        let clamped = if self.clamped {
            " (clamped to the limit when played)"
        } else {
            ""
        };
        format!(
            "{} {} = {}° at key {} (frame {frame}), {side} of {}°{clamped}",
            self.joint.name(),
            self.axis.name(),
            self.value,
            self.key,
            self.limit
        )
    }
}

/// Report lines for a set of violations: one a violation when they are few; one a joint and
/// axis (how many keys, the worst value and where) when a dense capture has many.
pub fn describe_all(violations: &[Violation], frames_per_second: u32) -> Vec<String> {
    const LISTED: usize = 20;
    if violations.len() <= LISTED {
        return violations
            .iter()
            .map(|v| v.describe(frames_per_second))
            .collect();
    }
    let mut groups: Vec<(Violation, usize)> = Vec::new();
    for v in violations {
        let excess = |v: &Violation| (v.value - v.limit).abs();
        match groups
            .iter_mut()
            .find(|(g, _)| g.joint == v.joint && g.axis == v.axis)
        {
            Some((worst, count)) => {
                *count += 1;
                if excess(v) > excess(worst) {
                    *worst = *v;
                }
            }
            None => groups.push((*v, 1)),
        }
    }
    groups
        .iter()
        .map(|(worst, count)| {
            format!(
                "{} {} beyond its limit at {count} keys; worst: {}",
                worst.joint.name(),
                worst.axis.name(),
                worst.describe(frames_per_second)
            )
        })
        .collect()
}

/// Every key at which a joint lies outside its range, in key order.
pub fn check_limits(clip: &Clip, limits: &JointLimits) -> Vec<Violation> {
    let mut violations = Vec::new();
    for (key_index, key) in clip.keys.iter().enumerate() {
        for joint in Joint::ALL {
            let limit = limits.get(joint);
            for axis in Axis::ALL {
                let value = key.pose.angle(joint.child(), axis);
                if let Some(bound) = limit.range(axis).exceeded_bound(value) {
                    violations.push(Violation {
                        joint,
                        axis,
                        key: key_index,
                        time: key.time,
                        value,
                        limit: bound,
                        clamped: limit.clamped,
                    });
                }
            }
        }
    }
    violations
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed_data::SeedWalk;
    use std::path::Path;

    #[test]
    fn the_seed_walk_passes_hip_extension_by_five_degrees() {
        let clip = SeedWalk::builtin().to_clip("walk");
        let violations = check_limits(&clip, &JointLimits::default());
        assert!(!violations.is_empty());
        for v in &violations {
            assert!(matches!(v.joint, Joint::LHip | Joint::RHip), "{v:?}");
            assert_eq!((v.axis, v.value, v.limit), (Axis::X, 35.0, 30.0));
        }
        let line = violations[0].describe(20);
        assert!(
            line.contains("hip x = 35° at key") && line.contains("maximum of 30°"),
            "{line}"
        );
    }

    #[test]
    fn the_abnormal_walk_bends_a_knee_backward() {
        let text = "0 0 0 0 20 -8 50 -15 0 0 -20 -8 0 15 0\n".to_string()
            + &"0 0 0 0 0 0 0 -20 0 0 0 0 0 0 0\n".repeat(4);
        let clip = SeedWalk::parse(&text, Path::new("x")).unwrap().to_clip("x");
        let violations = check_limits(&clip, &JointLimits::default());
        assert!(violations
            .iter()
            .any(|v| v.joint == Joint::LKnee && v.value < 0.0 && v.limit == 0.0));
    }

    #[test]
    fn many_violations_are_reported_once_per_joint_and_axis() {
        let mut clip = SeedWalk::builtin().to_clip("walk");
        for key in &mut clip.keys {
            key.pose.set_angle(body::Part::LLowerLeg, Axis::Y, 3.0);
            key.pose.set_angle(body::Part::RLowerLeg, Axis::Y, -2.0);
            key.pose.set_angle(body::Part::LToes, Axis::Z, 1.0);
        }
        clip.keys[4]
            .pose
            .set_angle(body::Part::LLowerLeg, Axis::Y, 9.0);
        let violations = check_limits(&clip, &JointLimits::default());
        assert!(violations.len() > 20);
        let lines = describe_all(&violations, 20);
        assert_eq!(lines.len(), 5, "{lines:?}"); // both hips' x, both knees' y, the toes' z
        let knee = lines.iter().find(|l| l.starts_with("l_knee y")).unwrap();
        assert!(
            knee.contains("at 9 keys") && knee.contains("= 9° at key 4"),
            "{knee}"
        );
    }

    #[test]
    fn wider_personal_limits_silence_the_report() {
        let clip = SeedWalk::builtin().to_clip("walk");
        let mut limits = JointLimits::default();
        for hip in [Joint::LHip, Joint::RHip] {
            limits.get_mut(hip).axes[0] = body::Range::new(-120.0, 40.0);
        }
        assert!(check_limits(&clip, &limits).is_empty());
    }
}
