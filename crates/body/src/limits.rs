//! Joint ranges of motion, per person. Defaults are the AAOS normal adult ranges (DESIGN.md §5)
//! mapped to our sign convention: a positive x rotation swings a hanging limb backward and tilts an
//! upward part forward; a positive z rotation swings a hanging part toward +x (the body's left);
//! a positive y rotation turns a part's front toward +x.

use crate::pose::Pose;
use crate::skeleton::{Axis, Joint, Side, JOINT_COUNT};

/// How far past a bound an angle may lie and still be inside: a motion held at a bound and
/// read back from a file (a BVH retargeted onto the same body) carries float noise of about a
/// millionth of a degree there, which is no violation.
pub const RANGE_TOLERANCE_DEG: f32 = 1e-3;

/// The allowed interval of one rotation, degrees, `min <= max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub min: f32,
    pub max: f32,
}

impl Range {
    pub const fn new(min: f32, max: f32) -> Range {
        Range { min, max }
    }

    pub fn contains(&self, value: f32) -> bool {
        self.exceeded_bound(value).is_none()
    }

    /// The bound a value lies beyond by more than [`RANGE_TOLERANCE_DEG`], if any.
    pub fn exceeded_bound(&self, value: f32) -> Option<f32> {
        if value < self.min - RANGE_TOLERANCE_DEG {
            Some(self.min)
        } else if value > self.max + RANGE_TOLERANCE_DEG {
            Some(self.max)
        } else {
            None
        }
    }

    pub fn clamp(&self, value: f32) -> f32 {
        value.clamp(self.min, self.max)
    }

    fn mirrored(self) -> Range {
        Range::new(-self.max, -self.min)
    }
}

/// The range of one joint on each axis. `clamped` makes the range a hard bound (OpenSim's
/// `clamped` coordinate); otherwise it only reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimit {
    pub axes: [Range; 3],
    pub clamped: bool,
}

impl JointLimit {
    pub fn range(&self, axis: Axis) -> Range {
        self.axes[axis.index()]
    }
}

/// Limits for every joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimits {
    joints: [JointLimit; JOINT_COUNT],
}

impl JointLimits {
    pub fn get(&self, joint: Joint) -> &JointLimit {
        &self.joints[joint.index()]
    }

    pub fn get_mut(&mut self, joint: Joint) -> &mut JointLimit {
        &mut self.joints[joint.index()]
    }

    /// The joints whose angles in `pose` lie outside their ranges on some axis.
    pub fn violated_by<'a>(&'a self, pose: &'a Pose) -> impl Iterator<Item = Joint> + 'a {
        Joint::ALL.into_iter().filter(move |&joint| {
            let limit = self.get(joint);
            Axis::ALL
                .into_iter()
                .any(|axis| !limit.range(axis).contains(pose.angle(joint.child(), axis)))
        })
    }
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits {
            joints: Joint::ALL.map(|joint| JointLimit {
                axes: default_axes(joint),
                clamped: false,
            }),
        }
    }
}

/// AAOS ranges for a left-side or central joint, as [x, y, z]. For the right side the y and z
/// ranges are mirrored (abduction and outward rotation change sign).
fn default_axes(joint: Joint) -> [Range; 3] {
    let r = Range::new;
    let left_or_centre = match joint {
        // Flexion tilts the head forward (+x): flexion 45, extension 45; rotation 80; lateral bend 45.
        Joint::Neck => [r(-45.0, 45.0), r(-80.0, 80.0), r(-45.0, 45.0)],
        // Trunk flexion 80 (+x), extension 25; rotation 45; lateral bend 35.
        Joint::Waist => [r(-25.0, 80.0), r(-45.0, 45.0), r(-35.0, 35.0)],
        // Shoulder flexion 180 (arm forward, −x), extension 60; internal rotation 70 (front turns
        // inward, −y on the left), external 90; abduction 180 (+z on the left), adduction 50.
        Joint::LShoulder | Joint::RShoulder => [r(-180.0, 60.0), r(-70.0, 90.0), r(-50.0, 180.0)],
        // Elbow flexion 150 (forearm forward, −x); forearm pronation/supination 80 about its length.
        Joint::LElbow | Joint::RElbow => [r(-150.0, 0.0), r(-80.0, 80.0), r(0.0, 0.0)],
        // Wrist flexion 80 (palm side forward, −x), extension 70; radial 20 / ulnar 30 deviation.
        Joint::LWrist | Joint::RWrist => [r(-80.0, 70.0), r(0.0, 0.0), r(-30.0, 20.0)],
        // Hip flexion 120 (leg forward, −x), extension 30; internal 45 / external 45 rotation;
        // abduction 45 (+z on the left), adduction 30.
        Joint::LHip | Joint::RHip => [r(-120.0, 30.0), r(-45.0, 45.0), r(-30.0, 45.0)],
        // Knee flexion 135 (shank backward, +x), extension 0; no other axis.
        Joint::LKnee | Joint::RKnee => [r(0.0, 135.0), r(0.0, 0.0), r(0.0, 0.0)],
        // Ankle plantarflexion 50 (toes down, +x), dorsiflexion 20; inversion 35 / eversion 15
        // about the foot's length (z; inversion turns the sole inward, −z on the left).
        Joint::LAnkle | Joint::RAnkle => [r(-20.0, 50.0), r(0.0, 0.0), r(-35.0, 15.0)],
        // The thoracic share of the trunk's range (ours; AAOS gives the trunk as a whole, which
        // the waist keeps): flexion 40, extension 20, rotation 35, lateral bend 25.
        Joint::Chest => [r(-20.0, 40.0), r(-35.0, 35.0), r(-25.0, 25.0)],
        // Toes at the first metatarsophalangeal joint: extension 70 (toes up, −x), flexion 45.
        Joint::LToe | Joint::RToe => [r(-70.0, 45.0), r(0.0, 0.0), r(0.0, 0.0)],
    };
    match joint.side() {
        Side::Right => {
            let [x, y, z] = left_or_centre;
            [x, y.mirrored(), z.mirrored()]
        }
        _ => left_or_centre,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_match_aaos_in_our_convention() {
        let limits = JointLimits::default();
        let hip = limits.get(Joint::LHip).range(Axis::X);
        assert_eq!((hip.min, hip.max), (-120.0, 30.0));
        let knee = limits.get(Joint::RKnee).range(Axis::X);
        assert_eq!((knee.min, knee.max), (0.0, 135.0));
        let elbow = limits.get(Joint::LElbow).range(Axis::X);
        assert_eq!((elbow.min, elbow.max), (-150.0, 0.0));
        // Abduction is +z on the left and −z on the right.
        assert!(limits.get(Joint::LShoulder).range(Axis::Z).contains(170.0));
        assert!(limits.get(Joint::RShoulder).range(Axis::Z).contains(-170.0));
        assert!(!limits.get(Joint::RShoulder).range(Axis::Z).contains(170.0));
    }

    #[test]
    fn every_default_range_is_ordered() {
        let limits = JointLimits::default();
        for joint in Joint::ALL {
            for axis in Axis::ALL {
                let range = limits.get(joint).range(axis);
                assert!(range.min <= range.max, "{joint:?} {axis:?}");
            }
        }
    }

    #[test]
    fn a_pose_violates_the_joints_it_takes_out_of_range() {
        let limits = JointLimits::default();
        let mut pose = Pose::default();
        assert_eq!(limits.violated_by(&pose).count(), 0);
        pose.set_angle(Joint::LKnee.child(), Axis::X, -10.0);
        pose.set_angle(Joint::RHip.child(), Axis::X, 20.0);
        assert_eq!(
            limits.violated_by(&pose).collect::<Vec<_>>(),
            [Joint::LKnee]
        );
    }

    #[test]
    fn exceeded_bound_names_the_nearer_side() {
        let range = Range::new(-10.0, 20.0);
        assert_eq!(range.exceeded_bound(25.0), Some(20.0));
        assert_eq!(range.exceeded_bound(-11.0), Some(-10.0));
        assert_eq!(range.exceeded_bound(5.0), None);
        // Float noise at a bound is inside; a hundredth of a degree past it is not.
        assert!(range.contains(20.0 + RANGE_TOLERANCE_DEG / 2.0));
        assert!(range.contains(-10.0 - RANGE_TOLERANCE_DEG / 2.0));
        assert_eq!(range.exceeded_bound(20.01), Some(20.0));
        assert!(!Range::new(0.0, 0.0).contains(-0.01));
        assert_eq!(range.clamp(25.0), 20.0);
    }
}
