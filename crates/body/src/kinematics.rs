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

/// How a posed body meets the floor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ground {
    /// The lowest point of the drawn geometry rests on y = 0 (keyframes; the seed's rule).
    #[default]
    Contact,
    /// The base stands at its rest height plus the pose's vertical root translation (motion
    /// capture, whose own floor contact is in the data).
    Capture,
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

    /// Where a part's joint sits in its parent's frame (the base's is the origin).
    pub fn rest_offset(&self, part: Part) -> Vec3 {
        self.offsets[part.index()].into()
    }

    /// The far end of a part that ends a chain (the top of the head, the hand's end, the tips of
    /// the toes on the sole), in the part's frame; `None` for parts that other parts hang from.
    pub fn end_site(&self, part: Part) -> Option<Vec3> {
        let g = |m| self.size.get(m);
        match part {
            Part::Head => Some(Vec3::new(0.0, g(M::HeadJointSize) + g(M::HeadHeight), 0.0)),
            Part::LHand | Part::RHand => {
                Some(Vec3::new(0.0, -(g(M::HandJointSize) + g(M::Hand)), 0.0))
            }
            Part::LToes | Part::RToes => {
                Some(Vec3::new(0.0, -g(M::FootHeight) / 2.0, g(M::ToeLength)))
            }
            _ => None,
        }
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
    /// the primitives). The pose's horizontal root translation is kept.
    pub fn pose_into(&self, pose: &Pose, out: &mut PosedBody) {
        self.pose_into_grounded(pose, Ground::Contact, out);
    }

    /// Forward kinematics into `out`, grounded as asked.
    pub fn pose_into_grounded(&self, pose: &Pose, ground: Ground, out: &mut PosedBody) {
        let root = match ground {
            Ground::Contact => Vec3A::new(pose.translation.x, 0.0, pose.translation.z),
            Ground::Capture => {
                Vec3A::from(pose.translation) + Vec3A::new(0.0, self.standing_base_height, 0.0)
            }
        };
        for part in Part::TOP_DOWN {
            let i = part.index();
            let parent = match part.parent() {
                Some(parent) => out.parts[parent.index()],
                None => Affine3A::from_translation(root.into()),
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
        if ground == Ground::Contact {
            let lift = Vec3A::new(0.0, -lowest, 0.0);
            for frame in &mut out.parts {
                frame.translation += lift;
            }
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
        // The chest joint splits the torso's box: the abdomen below, the chest above.
        Part::Chest => Vec3::new(
            0.0,
            g(M::TorsoJointSize) + g(M::TorsoHeight) - g(M::ChestHeight),
            0.0,
        ),
        Part::Head => Vec3::new(0.0, g(M::ChestHeight) + g(M::HeadJointSize), 0.0),
        Part::LUpperArm | Part::RUpperArm => Vec3::new(
            x * (g(M::TorsoWidth) / 2.0 + g(M::UpArmJointSize)),
            g(M::ChestHeight) - g(M::UpArmJointSize),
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
        // The toe joint splits the foot's box at the ball of the foot, halfway up the box.
        Part::LToes | Part::RToes => Vec3::new(
            0.0,
            -(g(M::FootJointSize) + g(M::FootHeight) / 2.0),
            toe_joint_z(s),
        ),
    }
}

/// How far forward of the ankle the toe joint sits: the foot's box runs from half its width
/// behind the ankle to `foot` in front of that.
fn toe_joint_z(s: &BodySize) -> f32 {
    s.get(M::Foot) - s.get(M::FootWidth) / 2.0 - s.get(M::ToeLength)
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
            let height = g(M::TorsoHeight) - g(M::ChestHeight);
            vec![
                sphere(joint),
                cuboid(
                    Vec3::new(0.0, joint + height / 2.0, 0.0),
                    Vec3::new(g(M::TorsoWidth), height, g(M::Torso)),
                ),
            ]
        }
        // No sphere: the chest joint lies inside the torso's box.
        Part::Chest => {
            let height = g(M::ChestHeight);
            vec![cuboid(
                Vec3::new(0.0, height / 2.0, 0.0),
                Vec3::new(g(M::TorsoWidth), height, g(M::Torso)),
            )]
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
            let (height, width) = (g(M::FootHeight), g(M::FootWidth));
            // The heel sits under the ankle; the foot points forward (+z) to the toe joint.
            let length = toe_joint_z(s) + width / 2.0;
            vec![
                sphere(joint),
                cuboid(
                    Vec3::new(0.0, -(joint + height / 2.0), length / 2.0 - width / 2.0),
                    Vec3::new(width, height, length),
                ),
            ]
        }
        // No sphere: the toes are the front of the foot's box, turning at its mid-height.
        Part::LToes | Part::RToes => {
            let length = g(M::ToeLength);
            vec![cuboid(
                Vec3::new(0.0, 0.0, length / 2.0),
                Vec3::new(g(M::FootWidth), g(M::FootHeight), length),
            )]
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

    /// The lowest and highest world point of a part's boxes along an axis.
    fn box_extent(body: &Body, posed: &PosedBody, parts: &[Part], axis: usize) -> (f32, f32) {
        body.place_primitives(posed)
            .filter(|p| p.shape == Shape::Box && parts.contains(&p.part))
            .flat_map(|p| {
                (0..8).map(move |i| {
                    let corner = Vec3::new(
                        if i & 1 == 0 { -1.0 } else { 1.0 },
                        if i & 2 == 0 { -1.0 } else { 1.0 },
                        if i & 4 == 0 { -1.0 } else { 1.0 },
                    );
                    p.transform.transform_point3(corner)[axis]
                })
            })
            .fold((f32::MAX, f32::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)))
    }

    #[test]
    fn the_new_joints_split_the_seed_boxes_without_changing_the_rest_look() {
        let body = body();
        let standing = body.pose(&Pose::default());
        let size = BodySize::default();
        // Abdomen and chest together are the seed's torso box, the chest on top.
        let (bottom, top) = box_extent(&body, &standing, &[Part::Torso, Part::Chest], 1);
        assert!((top - bottom - size.get(M::TorsoHeight)).abs() < 1e-5);
        let (chest_bottom, chest_top) = box_extent(&body, &standing, &[Part::Chest], 1);
        assert!((chest_top - top).abs() < 1e-6);
        assert!((chest_top - chest_bottom - size.get(M::ChestHeight)).abs() < 1e-5);
        // Foot and toes together are the seed's foot box, the toes in front.
        let (heel, front) = box_extent(&body, &standing, &[Part::LFoot, Part::LToes], 2);
        assert!((front - heel - size.get(M::Foot)).abs() < 1e-5);
        let (toes_back, toes_front) = box_extent(&body, &standing, &[Part::LToes], 2);
        assert!((toes_front - front).abs() < 1e-6);
        assert!((toes_front - toes_back - size.get(M::ToeLength)).abs() < 1e-5);
        // The arms and head hang from the chest at the seed's heights.
        let shoulder = standing.joint_position(Part::LUpperArm).y;
        assert!((top - size.get(M::UpArmJointSize) - shoulder).abs() < 1e-5);
    }

    #[test]
    fn toes_bend_upward_at_the_ball_of_the_foot() {
        let mut pose = Pose::default();
        pose.set_angle(Part::LToes, Axis::X, -40.0);
        let bent = body().pose(&pose);
        let standing = posed(&[]);
        let (_, tip_up) = box_extent(&body(), &bent, &[Part::LToes], 1);
        let (_, tip_flat) = box_extent(&body(), &standing, &[Part::LToes], 1);
        assert!(tip_up > tip_flat + 0.02, "{tip_up} vs {tip_flat}");
        assert!(bent.min_y.abs() < 1e-5);
    }

    #[test]
    fn capture_grounding_keeps_the_recorded_height_and_contact_only_the_horizontal() {
        let body = body();
        let pose = Pose {
            translation: Vec3::new(0.5, 0.3, -2.0),
            ..Pose::default()
        };
        let mut out = PosedBody::default();
        body.pose_into_grounded(&pose, Ground::Capture, &mut out);
        let rest = posed(&[]).joint_position(Part::Base);
        let base = out.joint_position(Part::Base);
        assert!((base - rest - pose.translation).length() < 1e-5, "{base}");
        assert!((out.min_y - 0.3).abs() < 1e-5 && (out.base_y - 0.3).abs() < 1e-5);
        body.pose_into_grounded(&pose, Ground::Contact, &mut out);
        let base = out.joint_position(Part::Base);
        assert!(
            (base - rest - Vec3::new(0.5, 0.0, -2.0)).length() < 1e-5,
            "{base}"
        );
        assert!(out.min_y.abs() < 1e-5);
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
