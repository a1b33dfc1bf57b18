//! Any clip on our body out as BVH: our skeleton (parts parents first, named as in our clip
//! files), Y-up, offsets in the body's own units (metres for a measured person), the root with
//! six channels and every other joint with three, in our rotation order (X, then Y, then Z).

use crate::bvh::{Axis, Bvh, Channel, ModelError, Skeleton};
use animation::Clip;
use body::{Body, Ground, Part, PosedBody};

const ROOT_CHANNELS: [Channel; 6] = [
    Channel::Position(Axis::X),
    Channel::Position(Axis::Y),
    Channel::Position(Axis::Z),
    Channel::Rotation(Axis::X),
    Channel::Rotation(Axis::Y),
    Channel::Rotation(Axis::Z),
];
const JOINT_CHANNELS: [Channel; 3] = [
    Channel::Rotation(Axis::X),
    Channel::Rotation(Axis::Y),
    Channel::Rotation(Axis::Z),
];

/// Our skeleton as a BVH hierarchy, in [`Part::TOP_DOWN`] order.
pub fn skeleton(body: &Body) -> Result<Skeleton, ModelError> {
    let mut skeleton = Skeleton::new();
    for part in Part::TOP_DOWN {
        let parent = part
            .parent()
            .and_then(|p| Part::TOP_DOWN.iter().position(|q| *q == p));
        let channels: &[Channel] = if parent.is_none() {
            &ROOT_CHANNELS
        } else {
            &JOINT_CHANNELS
        };
        let joint = skeleton.add_joint(part.name(), parent, body.rest_offset(part), channels)?;
        if let Some(end) = body.end_site(part) {
            skeleton.set_end_site(joint, end)?;
        }
    }
    Ok(skeleton)
}

/// Every frame of `clip` at `frames_per_second` (once through for a loop), grounded as asked.
pub fn clip_to_bvh(
    clip: &Clip,
    body: &Body,
    ground: Ground,
    frames_per_second: u32,
) -> Result<Bvh, ModelError> {
    let skeleton = skeleton(body)?;
    let frames = clip.frame_count(frames_per_second, 1);
    let mut motion = Vec::with_capacity(skeleton.channel_count() * frames as usize);
    let mut posed = PosedBody::default();
    for frame in 0..frames {
        let pose = clip.sample_frame(frame, frames_per_second);
        body.pose_into_grounded(&pose, ground, &mut posed);
        motion.extend(posed.joint_position(Part::Base).to_array());
        for part in Part::TOP_DOWN {
            motion.extend(pose.rotations[part.index()].to_array());
        }
    }
    Bvh::new(skeleton, 1.0 / f64::from(frames_per_second.max(1)), motion)
}
