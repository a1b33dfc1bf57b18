//! Turning a whole motion about the vertical: the same movement, facing another way.

use body::Part;
use glam::{EulerRot, Mat3, Vec3};

use crate::Clip;

impl Clip {
    /// Turns the motion by `degrees` about the world's vertical through the origin
    /// (counter-clockwise seen from above): the root's travel and its orientation turn, every
    /// other joint stays as it is. The root's angles are unwrapped from key to key.
    pub fn turn_about_vertical(&mut self, degrees: f32) {
        let turn = Mat3::from_rotation_y(degrees.to_radians());
        let base = Part::Base.index();
        let mut previous: Option<Vec3> = None;
        for key in &mut self.keys {
            let [x, y, z] = key.pose.rotations[base].to_array().map(f32::to_radians);
            let turned = turn * Mat3::from_euler(EulerRot::XYZ, x, y, z);
            let (x, y, z) = turned.to_euler(EulerRot::XYZ);
            let mut angles = Vec3::new(x, y, z) * (180.0 / std::f32::consts::PI);
            if let Some(before) = previous {
                angles += 360.0 * ((before - angles) / 360.0).round();
            }
            key.pose.rotations[base] = angles;
            key.pose.translation = turn * key.pose.translation;
            previous = Some(angles);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Clip, SeedWalk};
    use body::{Body, BodySize, Ground, Part, PosedBody};
    use glam::{Quat, Vec3};

    #[test]
    fn every_joint_turns_with_the_motion_and_nothing_else_changes() {
        let body = Body::new(BodySize::default());
        let mut walk: Clip = SeedWalk::builtin().to_clip("walk");
        for (i, key) in walk.keys.iter_mut().enumerate() {
            key.pose.translation = Vec3::new(0.3 * i as f32, 0.0, -0.2 * i as f32);
            key.pose.rotations[Part::Base.index()] = Vec3::new(5.0, 170.0 + 4.0 * i as f32, -3.0);
        }
        let mut turned = walk.clone();
        turned.turn_about_vertical(75.0);
        let spin = Quat::from_rotation_y(75f32.to_radians());
        let (mut a, mut b) = (PosedBody::default(), PosedBody::default());
        for key in 0..walk.keys.len() {
            body.pose_into_grounded(&walk.keys[key].pose, Ground::Capture, &mut a);
            body.pose_into_grounded(&turned.keys[key].pose, Ground::Capture, &mut b);
            for part in Part::ALL {
                let expected = spin * a.joint_position(part);
                let got = b.joint_position(part);
                assert!(
                    expected.distance(got) < 1e-4,
                    "{part:?}: {expected} vs {got}"
                );
            }
            for part in Part::ALL.into_iter().filter(|p| *p != Part::Base) {
                assert_eq!(
                    walk.keys[key].pose.rotations[part.index()],
                    turned.keys[key].pose.rotations[part.index()]
                );
            }
        }
        // Unwrapped: the root's yaw never jumps a whole turn between keys.
        for pair in turned.keys.windows(2) {
            let base = Part::Base.index();
            let step = pair[1].pose.rotations[base] - pair[0].pose.rotations[base];
            assert!(step.abs().max_element() < 90.0, "{step}");
        }
    }
}
