//! The file's own forward kinematics: a joint's local transform is
//! T(offset + position channels) · R(rotation channels in listed order, each about its own
//! axis, intrinsic, degrees), and a joint's world transform is its parent's times its local one.

use super::model::{Axis, Bvh, Channel, Joint, Skeleton};
use glam::{Quat, Vec3};
use std::ops::Mul;

/// A rigid placement: rotate, then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub translation: Vec3,
    pub rotation: Quat,
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
    };

    pub fn transform_point(&self, point: Vec3) -> Vec3 {
        self.translation + self.rotation * point
    }
}

impl Mul for Transform {
    type Output = Transform;
    /// `self` applied after `child` (the child expressed in `self`'s frame).
    fn mul(self, child: Transform) -> Transform {
        Transform {
            translation: self.transform_point(child.translation),
            rotation: (self.rotation * child.rotation).normalize(),
        }
    }
}

impl Joint {
    /// The joint's placement in its parent's frame for one frame of the motion. Values missing
    /// from `frame` count as 0, so `&[]` gives the rest pose.
    pub fn local_transform(&self, frame: &[f32]) -> Transform {
        let mut translation = self.offset();
        let mut rotation = Quat::IDENTITY;
        let values = frame.get(self.channel_start()..).unwrap_or(&[]);
        for (i, channel) in self.channels().iter().enumerate() {
            let value = values.get(i).copied().unwrap_or(0.0);
            match *channel {
                Channel::Position(axis) => translation += unit(axis) * value,
                Channel::Rotation(axis) => {
                    rotation *= Quat::from_axis_angle(unit(axis), value.to_radians())
                }
            }
        }
        Transform {
            translation,
            rotation,
        }
    }
}

fn unit(axis: Axis) -> Vec3 {
    match axis {
        Axis::X => Vec3::X,
        Axis::Y => Vec3::Y,
        Axis::Z => Vec3::Z,
    }
}

/// Every joint's world placement at one frame (in the file's units and axes), and the world
/// position of every End Site.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldPose {
    /// Per joint, in skeleton order: `translation` is the joint's position, `rotation` its
    /// orientation.
    pub joints: Vec<Transform>,
    /// Per joint: where its End Site is, if it has one.
    pub end_sites: Vec<Option<Vec3>>,
}

impl WorldPose {
    pub fn position(&self, joint: usize) -> Option<Vec3> {
        self.joints.get(joint).map(|t| t.translation)
    }

    pub fn orientation(&self, joint: usize) -> Option<Quat> {
        self.joints.get(joint).map(|t| t.rotation)
    }
}

impl Skeleton {
    /// Forward kinematics of one frame's values (`&[]` for the rest pose) into `pose`,
    /// reusing its storage.
    pub fn world_pose_into(&self, frame: &[f32], pose: &mut WorldPose) {
        pose.joints.clear();
        pose.end_sites.clear();
        for joint in self.joints() {
            let local = joint.local_transform(frame);
            // Parents come first, so the parent's world transform is already there.
            let world = match joint.parent().and_then(|p| pose.joints.get(p)) {
                Some(parent) => *parent * local,
                None => local,
            };
            pose.joints.push(world);
            pose.end_sites
                .push(joint.end_site().map(|site| world.transform_point(site)));
        }
    }

    /// The skeleton with every channel at 0: offsets only.
    pub fn rest_pose(&self) -> WorldPose {
        let mut pose = WorldPose::default();
        self.world_pose_into(&[], &mut pose);
        pose
    }
}

impl Bvh {
    /// `joint`'s placement in its parent's frame at `frame`.
    pub fn local_transform(&self, joint: usize, frame: usize) -> Option<Transform> {
        Some(
            self.joints()
                .get(joint)?
                .local_transform(self.frame(frame)?),
        )
    }

    /// Every joint's world placement at `frame`.
    pub fn world_pose(&self, frame: usize) -> Option<WorldPose> {
        let mut pose = WorldPose::default();
        self.world_pose_into(frame, &mut pose).then_some(pose)
    }

    /// As [`Bvh::world_pose`], reusing `pose`; false (and `pose` untouched) past the last frame.
    pub fn world_pose_into(&self, frame: usize, pose: &mut WorldPose) -> bool {
        match self.frame(frame) {
            Some(values) => {
                self.skeleton().world_pose_into(values, pose);
                true
            }
            None => false,
        }
    }
}
