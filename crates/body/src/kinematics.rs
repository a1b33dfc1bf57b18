//! The body's rest layout (where each joint sits on its parent, what each part is drawn as) and
//! forward kinematics with ground contact.
//!
//! Layout, the seed's convention (§4.1, §5.2.1): each part hangs from a joint drawn as a sphere
//! at the part's origin; the part's box starts where the sphere ends, and the next joint's
//! sphere touches the box's far end. Measures are the seed's names in [`Measure`].

use crate::pose::{rotate, Pose};
use crate::size::{BodySize, Measure as M};
use crate::skeleton::{Part, PART_COUNT};
use glam::{Affine3A, Vec3, Vec3A};

/// A drawable primitive's kind: the unit cube `[-1, 1]³` or the unit-radius sphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Box,
    Sphere,
}

/// A primitive of a part, in the part's frame: the unit shape scaled by `scale` (half extents,
/// or radii) and centred at `centre`. Primitives are axis-aligned in their part's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartPrimitive {
    pub part: Part,
    pub shape: Shape,
    pub scale: Vec3A,
    pub centre: Vec3A,
}

impl PartPrimitive {
    /// The primitive placed by its part's world frame.
    fn placed(&self, frame: &Affine3A) -> Affine3A {
        let m = &frame.matrix3;
        Affine3A {
            matrix3: glam::Mat3A::from_cols(
                m.x_axis * self.scale.x,
                m.y_axis * self.scale.y,
                m.z_axis * self.scale.z,
            ),
            translation: frame.transform_point3a(self.centre),
        }
    }

    /// The lowest y of the primitive under its part's world frame, without placing it.
    fn lowest_y(&self, frame: &Affine3A) -> f32 {
        let m = &frame.matrix3;
        let row_y = Vec3A::new(m.x_axis.y, m.y_axis.y, m.z_axis.y);
        let centre_y = row_y.dot(self.centre) + frame.translation.y;
        let reach = row_y * self.scale;
        centre_y
            - match self.shape {
                Shape::Box => reach.abs().element_sum(),
                Shape::Sphere => reach.length(),
            }
    }
}

/// A primitive placed in the world: `transform` maps the unit shape into world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PosedPrimitive {
    pub part: Part,
    pub shape: Shape,
    pub transform: Affine3A,
}

/// A person's body as immutable runtime data: parents, rest offsets and primitives.
#[derive(Clone, Debug)]
pub struct Body {
    size: BodySize,
    /// Where each part's origin (its joint) sits in its parent's frame.
    offsets: [Vec3A; PART_COUNT],
    primitives: Vec<PartPrimitive>,
    /// The base's height above the floor when standing with every angle 0.
    standing_base_height: f32,
    /// Floor to the top of the head when standing with every angle 0.
    standing_height: f32,
}

/// The world placement of every part for one pose, grounded. The drawable primitives follow
/// from it with [`Body::place_primitives`].
#[derive(Clone, Debug, Default)]
pub struct PosedBody {
    /// Part frames in the world, indexed by [`Part::index`].
    pub parts: [Affine3A; PART_COUNT],
    /// The base's vertical displacement from its standing height (the seed's `base_move`).
    pub base_y: f32,
    /// The lowest point of the drawn geometry (0 when grounded).
    pub min_y: f32,
}

impl PosedBody {
    /// The world position of a part's joint (for the base, its centre).
    pub fn joint_position(&self, part: Part) -> Vec3 {
        self.parts[part.index()].translation.into()
    }
}

impl Body {
    pub fn new(size: BodySize) -> Body {
        let offsets = Part::ALL.map(|part| Vec3A::from(rest_offset(&size, part)));
        let primitives = Part::ALL
            .iter()
            .flat_map(|part| part_primitives(&size, *part))
            .collect();
        let mut body = Body {
            size,
            offsets,
            primitives,
            standing_base_height: 0.0,
            standing_height: 0.0,
        };
        let standing = body.pose(&Pose::default());
        body.standing_base_height = standing.parts[Part::Base.index()].translation.y;
        body.standing_height = body
            .place_primitives(&standing)
            .map(|p| highest_point(p.shape, &p.transform))
            .fold(f32::MIN, f32::max);
        body
    }

    pub fn size(&self) -> &BodySize {
        &self.size
    }

    /// The rest primitives in part frames.
    pub fn part_primitives(&self) -> &[PartPrimitive] {
        &self.primitives
    }

    /// Height from the floor to the top of the head when standing straight.
    pub fn standing_height(&self) -> f32 {
        self.standing_height
    }

    pub fn pose(&self, pose: &Pose) -> PosedBody {
        let mut posed = PosedBody::default();
        self.pose_into(pose, &mut posed);
        posed
    }

    /// Forward kinematics into `out`, then ground contact: the base moves vertically so the
    /// lowest point of the geometry rests on y = 0 (found from the part frames, without placing
    /// the primitives).
    pub fn pose_into(&self, pose: &Pose, out: &mut PosedBody) {
        for part in Part::TOP_DOWN {
            let i = part.index();
            let parent = match part.parent() {
                Some(parent) => out.parts[parent.index()],
                None => Affine3A::IDENTITY,
            };
            out.parts[i] = Affine3A {
                matrix3: rotate(parent.matrix3, pose.rotations[i]),
                translation: parent.transform_point3a(self.offsets[i]),
            };
        }
        let (lowest, lowest_index) = self
            .primitives
            .iter()
            .enumerate()
            .map(|(index, p)| (p.lowest_y(&out.parts[p.part.index()]), index))
            .fold((f32::MAX, 0), |a, b| if b.0 < a.0 { b } else { a });
        let lift = Vec3A::new(0.0, -lowest, 0.0);
        for frame in &mut out.parts {
            frame.translation += lift;
        }
        out.base_y = out.parts[Part::Base.index()].translation.y - self.standing_base_height;
        // Measured again on the lowest primitive after the lift, not assumed to be 0.
        out.min_y = self
            .primitives
            .get(lowest_index)
            .map_or(0.0, |p| p.lowest_y(&out.parts[p.part.index()]));
    }

    /// The drawable primitives of a posed body in the world: a joint sphere and a box per part.
    pub fn place_primitives<'a>(
        &'a self,
        posed: &'a PosedBody,
    ) -> impl ExactSizeIterator<Item = PosedPrimitive> + 'a {
        self.primitives.iter().map(|p| PosedPrimitive {
            part: p.part,
            shape: p.shape,
            transform: p.placed(&posed.parts[p.part.index()]),
        })
    }
}

/// The lowest y of a unit shape under an affine map. For the cube, each axis contributes its
/// full extent; for the sphere (an ellipsoid after the map), the length of the matrix's y row.
pub fn lowest_point(shape: Shape, transform: &Affine3A) -> f32 {
    transform.translation.y - vertical_reach(shape, transform)
}

pub fn highest_point(shape: Shape, transform: &Affine3A) -> f32 {
    transform.translation.y + vertical_reach(shape, transform)
}

fn vertical_reach(shape: Shape, transform: &Affine3A) -> f32 {
    let m = &transform.matrix3;
    let row_y = Vec3::new(m.x_axis.y, m.y_axis.y, m.z_axis.y);
    match shape {
        Shape::Box => row_y.abs().element_sum(),
        Shape::Sphere => row_y.length(),
    }
}

fn side_sign(part: Part) -> f32 {
    match part.side() {
        crate::skeleton::Side::Right => -1.0,
        _ => 1.0,
    }
}

/// Where a part's joint sits in its parent's frame.
fn rest_offset(s: &BodySize, part: Part) -> Vec3 {
    let g = |m| s.get(m);
    let x = side_sign(part);
    match part {
        Part::Base => Vec3::ZERO,
        Part::Torso => Vec3::new(0.0, g(M::BaseHeight) / 2.0 + g(M::TorsoJointSize), 0.0),
        Part::Head => Vec3::new(
            0.0,
            g(M::TorsoJointSize) + g(M::TorsoHeight) + g(M::HeadJointSize),
            0.0,
        ),
        Part::LUpperArm | Part::RUpperArm => Vec3::new(
            x * (g(M::TorsoWidth) / 2.0 + g(M::UpArmJointSize)),
            g(M::TorsoJointSize) + g(M::TorsoHeight) - g(M::UpArmJointSize),
            0.0,
        ),
        Part::LLowerArm | Part::RLowerArm => Vec3::new(
            0.0,
            -(g(M::UpArmJointSize) + g(M::UpArmHeight) + g(M::LoArmJointSize)),
            0.0,
        ),
        Part::LHand | Part::RHand => Vec3::new(
            0.0,
            -(g(M::LoArmJointSize) + g(M::LoArmHeight) + g(M::HandJointSize)),
            0.0,
        ),
        // The seed: the hip at (±(TORSO_WIDTH/2 − UP_LEG_JOINT_SIZE), −(BASE_HEIGHT/2 + UP_LEG_JOINT_SIZE)).
        Part::LUpperLeg | Part::RUpperLeg => Vec3::new(
            x * (g(M::TorsoWidth) / 2.0 - g(M::UpLegJointSize)),
            -(g(M::BaseHeight) / 2.0 + g(M::UpLegJointSize)),
            0.0,
        ),
        Part::LLowerLeg | Part::RLowerLeg => Vec3::new(
            0.0,
            -(g(M::UpLegJointSize) + g(M::UpLegHeight) + g(M::LoLegJointSize)),
            0.0,
        ),
        Part::LFoot | Part::RFoot => Vec3::new(
            0.0,
            -(g(M::LoLegJointSize) + g(M::LoLegHeight) + g(M::FootJointSize)),
            0.0,
        ),
    }
}

/// What a part is drawn as, in its own frame: its joint sphere and its box.
fn part_primitives(s: &BodySize, part: Part) -> Vec<PartPrimitive> {
    let g = |m| s.get(m);
    let sphere = |radius: f32| PartPrimitive {
        part,
        shape: Shape::Sphere,
        scale: Vec3A::splat(radius),
        centre: Vec3A::ZERO,
    };
    let cuboid = |centre: Vec3, size: Vec3| PartPrimitive {
        part,
        shape: Shape::Box,
        scale: Vec3A::from(size / 2.0),
        centre: centre.into(),
    };
    // A box hanging below the joint sphere of radius `joint`.
    let hanging = |joint: M, height: M, width: M, depth: f32| {
        let (joint, height, width) = (g(joint), g(height), g(width));
        vec![
            sphere(joint),
            cuboid(
                Vec3::new(0.0, -(joint + height / 2.0), 0.0),
                Vec3::new(width, height, depth),
            ),
        ]
    };
    match part {
        Part::Base => {
            vec![cuboid(
                Vec3::ZERO,
                Vec3::new(g(M::BaseWidth), g(M::BaseHeight), g(M::Torso)),
            )]
        }
        Part::Torso => {
            let joint = g(M::TorsoJointSize);
            let height = g(M::TorsoHeight);
            vec![
                sphere(joint),
                cuboid(
                    Vec3::new(0.0, joint + height / 2.0, 0.0),
                    Vec3::new(g(M::TorsoWidth), height, g(M::Torso)),
                ),
            ]
        }
        Part::Head => {
            let joint = g(M::HeadJointSize);
            let (height, width) = (g(M::HeadHeight), g(M::HeadWidth));
            vec![
                sphere(joint),
                PartPrimitive {
                    part,
                    shape: Shape::Sphere,
                    scale: Vec3A::new(width, height, width) / 2.0,
                    centre: Vec3A::new(0.0, joint + height / 2.0, 0.0),
                },
            ]
        }
        Part::LUpperArm | Part::RUpperArm => hanging(
            M::UpArmJointSize,
            M::UpArmHeight,
            M::UpArmWidth,
            g(M::UpArmWidth),
        ),
        Part::LLowerArm | Part::RLowerArm => hanging(
            M::LoArmJointSize,
            M::LoArmHeight,
            M::LoArmWidth,
            g(M::LoArmWidth),
        ),
        Part::LHand | Part::RHand => hanging(
            M::HandJointSize,
            M::Hand,
            M::HandWidth,
            g(M::HandWidth) / 2.0,
        ),
        Part::LUpperLeg | Part::RUpperLeg => hanging(
            M::UpLegJointSize,
            M::UpLegHeight,
            M::UpLegWidth,
            g(M::UpLegWidth),
        ),
        Part::LLowerLeg | Part::RLowerLeg => hanging(
            M::LoLegJointSize,
            M::LoLegHeight,
            M::LoLegWidth,
            g(M::LoLegWidth),
        ),
        Part::LFoot | Part::RFoot => {
            let joint = g(M::FootJointSize);
            let (height, width, length) = (g(M::FootHeight), g(M::FootWidth), g(M::Foot));
            // The heel sits under the ankle; the toes point forward (+z).
            vec![
                sphere(joint),
                cuboid(
                    Vec3::new(0.0, -(joint + height / 2.0), length / 2.0 - width / 2.0),
                    Vec3::new(width, height, length),
                ),
            ]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::Axis;

    fn body() -> Body {
        Body::new(BodySize::default())
    }

    fn posed(angles: &[(Part, f32)]) -> PosedBody {
        let mut pose = Pose::default();
        for (part, degrees) in angles {
            pose.set_angle(*part, Axis::X, *degrees);
        }
        body().pose(&pose)
    }

    #[test]
    fn standing_body_is_grounded_with_the_seed_leg_height() {
        let standing = posed(&[]);
        assert!(standing.min_y.abs() < 1e-5);
        assert!(standing.base_y.abs() < 1e-6);
        let size = BodySize::default();
        // The hip sphere's top to the sole is LEG_HEIGHT; the base's centre sits above it.
        let expected = size.get(M::LegHeight) + size.get(M::BaseHeight) / 2.0;
        let base = standing.joint_position(Part::Base).y;
        assert!((base - expected).abs() < 1e-5, "{base} vs {expected}");
    }

    #[test]
    fn left_is_plus_x() {
        let standing = posed(&[]);
        assert!(standing.joint_position(Part::LUpperLeg).x > 0.0);
        assert!(standing.joint_position(Part::LUpperArm).x > 0.0);
        assert!(standing.joint_position(Part::RFoot).x < 0.0);
    }

    #[test]
    fn a_leg_at_minus_30_is_in_front_and_at_plus_30_behind() {
        let pose = posed(&[(Part::LUpperLeg, -30.0), (Part::RUpperLeg, 30.0)]);
        let hip_z = pose.joint_position(Part::LUpperLeg).z;
        assert!(pose.joint_position(Part::LLowerLeg).z > hip_z + 0.1);
        assert!(pose.joint_position(Part::RLowerLeg).z < hip_z - 0.1);
    }

    #[test]
    fn bent_legs_lower_the_base_and_stay_grounded() {
        let pose = posed(&[
            (Part::LUpperLeg, -40.0),
            (Part::LLowerLeg, 80.0),
            (Part::RUpperLeg, -40.0),
            (Part::RLowerLeg, 80.0),
        ]);
        assert!(pose.base_y < -0.05, "base_y {}", pose.base_y);
        assert!(pose.min_y.abs() < 1e-5);
    }

    #[test]
    fn lowest_point_of_a_turned_box_reaches_its_corner() {
        let transform = Affine3A::from_rotation_z(std::f32::consts::FRAC_PI_4);
        let expected = -std::f32::consts::SQRT_2;
        assert!((lowest_point(Shape::Box, &transform) - expected).abs() < 1e-6);
        let ellipsoid = Affine3A::from_scale(Vec3::new(3.0, 0.5, 2.0));
        assert!((lowest_point(Shape::Sphere, &ellipsoid) + 0.5).abs() < 1e-6);
    }

    #[test]
    fn ground_contact_shortcut_agrees_with_the_placed_primitives() {
        let body = body();
        let mut pose = Pose::default();
        for (i, part) in Part::ALL.into_iter().enumerate() {
            pose.rotations[part.index()] =
                Vec3::new(i as f32 * 17.0 - 90.0, i as f32 * 7.0, -(i as f32) * 11.0);
        }
        let posed = body.pose(&pose);
        for (rest, placed) in body
            .part_primitives()
            .iter()
            .zip(body.place_primitives(&posed))
        {
            let shortcut = rest.lowest_y(&posed.parts[rest.part.index()]);
            let direct = lowest_point(placed.shape, &placed.transform);
            assert!(
                (shortcut - direct).abs() < 1e-5,
                "{:?}: {shortcut} vs {direct}",
                rest.part
            );
        }
        let lowest = body
            .place_primitives(&posed)
            .map(|p| lowest_point(p.shape, &p.transform))
            .fold(f32::MAX, f32::min);
        assert!(lowest.abs() < 1e-5 && posed.min_y.abs() < 1e-5);
    }

    #[test]
    fn bone_lengths_do_not_change_with_the_pose() {
        let a = posed(&[]);
        let b = posed(&[
            (Part::LUpperArm, 70.0),
            (Part::LLowerArm, -90.0),
            (Part::Torso, 20.0),
            (Part::Base, -15.0),
        ]);
        for part in Part::ALL {
            if let Some(parent) = part.parent() {
                let la = a.joint_position(part).distance(a.joint_position(parent));
                let lb = b.joint_position(part).distance(b.joint_position(parent));
                assert!((la - lb).abs() < 1e-5, "{part:?}: {la} vs {lb}");
            }
        }
    }
}
