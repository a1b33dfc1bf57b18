//! A pose: the rotation of every part relative to its parent (the base's is the root's), and
//! where the root has moved.

use crate::limits::JointLimits;
use crate::skeleton::{Axis, Joint, Part, PART_COUNT};
use glam::{Mat3A, Vec3};

/// Rotations in degrees, `[x, y, z]` per part, indexed by [`Part::index`].
///
/// The declared order: a part's rotation is `Rx(x) · Ry(y) · Rz(z)` in its parent's frame, that
/// is about x first, then the new y, then the newest z (the seed's future-work order, §6.2.2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    pub rotations: [Vec3; PART_COUNT],
    /// The base's displacement from where it stands at rest, in the body's units (motion
    /// capture walks forward); zero for the seed's keyframes. See [`crate::Ground`] for y.
    pub translation: Vec3,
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

/// `basis` turned by one part's `[x, y, z]` degrees in the declared order: `basis · Rx · Ry · Rz`.
#[inline]
pub(crate) fn rotate(basis: Mat3A, degrees: Vec3) -> Mat3A {
    // Each turn mixes two columns of the basis with one sine/cosine: much cheaper than building
    // three rotations and multiplying matrices, and a turn of 0° (most axes of a walk) is free.
    let (mut x, mut y, mut z) = (basis.x_axis, basis.y_axis, basis.z_axis);
    if degrees.x != 0.0 {
        let (sin, cos) = sin_cos_degrees(degrees.x);
        (y, z) = (y * cos + z * sin, z * cos - y * sin);
    }
    if degrees.y != 0.0 {
        let (sin, cos) = sin_cos_degrees(degrees.y);
        (x, z) = (x * cos - z * sin, x * sin + z * cos);
    }
    if degrees.z != 0.0 {
        let (sin, cos) = sin_cos_degrees(degrees.z);
        (x, y) = (x * cos + y * sin, y * cos - x * sin);
    }
    Mat3A::from_cols(x, y, z)
}

/// Sine and cosine of an angle in degrees. The reduction to a quarter turn is exact in degrees,
/// and the series on [−45°, 45°] are accurate to f32 precision; about 5× faster than the
/// platform's `sinf` + `cosf`, which dominate forward kinematics otherwise.
#[inline]
pub(crate) fn sin_cos_degrees(degrees: f32) -> (f32, f32) {
    // Rounding by truncation: `f32::round` is a library call on baseline x86-64.
    let quarter_turns = (degrees * (1.0 / 90.0) + 0.5f32.copysign(degrees)) as i32;
    let x = (degrees - 90.0 * quarter_turns as f32) * (std::f32::consts::PI / 180.0);
    let x2 = x * x;
    // Taylor coefficients as products, not divisions (a division costs ten multiplies).
    const S: [f32; 4] = [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0];
    const C: [f32; 5] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
    ];
    let sin = x * (1.0 + x2 * (S[0] + x2 * (S[1] + x2 * (S[2] + x2 * S[3]))));
    let cos = 1.0 + x2 * (C[0] + x2 * (C[1] + x2 * (C[2] + x2 * (C[3] + x2 * C[4]))));
    match quarter_turns.rem_euclid(4) {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_degrees_matches_the_platform() {
        let mut worst = 0f64;
        for tenth in -72_000..=72_000 {
            let degrees = tenth as f32 / 10.0;
            let (sin, cos) = sin_cos_degrees(degrees);
            let exact = f64::from(degrees).to_radians();
            worst = worst
                .max((f64::from(sin) - exact.sin()).abs())
                .max((f64::from(cos) - exact.cos()).abs());
        }
        assert!(worst < 3e-7, "worst error {worst}");
        assert_eq!(sin_cos_degrees(90.0), (1.0, 0.0));
        assert_eq!(sin_cos_degrees(-180.0), (0.0, -1.0));
    }

    #[test]
    fn declared_order_is_x_then_y_then_z() {
        let (x, y, z) = (30f32, -20f32, 50f32);
        let expected = Mat3A::from_rotation_x(x.to_radians())
            * Mat3A::from_rotation_y(y.to_radians())
            * Mat3A::from_rotation_z(z.to_radians());
        let got = rotate(Mat3A::IDENTITY, Vec3::new(x, y, z));
        assert!(rotate(expected, Vec3::new(-25.0, 0.0, 0.0)).abs_diff_eq(
            expected * Mat3A::from_rotation_x((-25f32).to_radians()),
            1e-6
        ));
        assert!(got.abs_diff_eq(expected, 1e-6));
    }

    #[test]
    fn positive_x_swings_a_hanging_limb_backward() {
        let hanging = rotate(Mat3A::IDENTITY, Vec3::new(30.0, 0.0, 0.0)) * glam::Vec3A::NEG_Y;
        assert!(hanging.z < 0.0 && hanging.y < 0.0);
        let upward = rotate(Mat3A::IDENTITY, Vec3::new(30.0, 0.0, 0.0)) * glam::Vec3A::Y;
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
