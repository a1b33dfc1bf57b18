//! A pose: the rotation of every part relative to its parent (the base's is the root's).

use crate::limits::JointLimits;
use crate::skeleton::{Axis, Joint, Part, PART_COUNT};
use glam::{EulerRot, Mat3A, Vec3};

/// Rotations in degrees, `[x, y, z]` per part, indexed by [`Part::index`].
///
/// The declared order: a part's rotation is `Rx(x) · Ry(y) · Rz(z)` in its parent's frame, that
/// is about x first, then the new y, then the newest z (the seed's future-work order, §6.2.2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    pub rotations: [Vec3; PART_COUNT],
}

impl Pose {
    pub fn angle(&self, part: Part, axis: Axis) -> f32 {
        self.rotations[part.index()][axis.index()]
    }

    pub fn set_angle(&mut self, part: Part, axis: Axis, degrees: f32) {
        self.rotations[part.index()][axis.index()] = degrees;
    }

    /// The pose with every joint held inside its range where the person's limits say `clamped`.
    pub fn clamped(mut self, limits: &JointLimits) -> Pose {
        for joint in Joint::ALL {
            let limit = limits.get(joint);
            if limit.clamped {
                let rotation = &mut self.rotations[joint.child().index()];
                for axis in Axis::ALL {
                    rotation[axis.index()] = limit.range(axis).clamp(rotation[axis.index()]);
                }
            }
        }
        self
    }
}

/// The rotation matrix of one part's `[x, y, z]` degrees in the declared order.
pub(crate) fn rotation_matrix(degrees: Vec3) -> Mat3A {
    // Most joints of a walk turn about x only; one sine/cosine is much cheaper than three.
    if degrees.y == 0.0 && degrees.z == 0.0 {
        Mat3A::from_rotation_x(degrees.x.to_radians())
    } else {
        let r = degrees * (std::f32::consts::PI / 180.0);
        Mat3A::from_euler(EulerRot::XYZ, r.x, r.y, r.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declared_order_is_x_then_y_then_z() {
        let (x, y, z) = (30f32, -20f32, 50f32);
        let expected = Mat3A::from_rotation_x(x.to_radians())
            * Mat3A::from_rotation_y(y.to_radians())
            * Mat3A::from_rotation_z(z.to_radians());
        let got = rotation_matrix(Vec3::new(x, y, z));
        assert!(got.abs_diff_eq(expected, 1e-6));
    }

    #[test]
    fn positive_x_swings_a_hanging_limb_backward() {
        let hanging = rotation_matrix(Vec3::new(30.0, 0.0, 0.0)) * glam::Vec3A::NEG_Y;
        assert!(hanging.z < 0.0 && hanging.y < 0.0);
        let upward = rotation_matrix(Vec3::new(30.0, 0.0, 0.0)) * glam::Vec3A::Y;
        assert!(upward.z > 0.0, "an upward part tilts forward");
    }

    #[test]
    fn clamping_only_touches_clamped_joints() {
        let mut limits = JointLimits::default();
        limits.get_mut(Joint::LKnee).clamped = true;
        let mut pose = Pose::default();
        pose.set_angle(Part::LLowerLeg, Axis::X, -20.0);
        pose.set_angle(Part::RLowerLeg, Axis::X, -20.0);
        let clamped = pose.clamped(&limits);
        assert_eq!(clamped.angle(Part::LLowerLeg, Axis::X), 0.0);
        assert_eq!(clamped.angle(Part::RLowerLeg, Axis::X), -20.0);
    }
}
