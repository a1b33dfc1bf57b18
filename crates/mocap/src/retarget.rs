//! Retargeting: a source skeleton's motion onto a [`Body`] of any size.
//!
//! Rest poses differ (CMU's arms out, T-poses, our arms down), so raw local angles are never
//! copied. Each of our parts takes the world orientation of the source joint mapped to it,
//! corrected by the fixed rotation between the two rests (found from the rest segment
//! directions), and then turned so that its segment points exactly where the source's segment
//! points at that frame (through any source joints we have no part for). Local angles follow
//! from the world orientations. The root travels as the source's, scaled by the ratio of hip
//! heights; its height is the capture's own, offset once so the lowest point of the whole motion
//! touches the floor.

use crate::bvh::{Bvh, WorldPose};
use crate::joint_map::JointMap;
use animation::{Clip, Keyframe, Repeat};
use body::{Body, Ground, Part, Pose, PosedBody};
use glam::{EulerRot, Mat3, Quat, Vec3};

/// A motion on our body, ready to play: the clip carries the capture's rate (rounded to whole
/// frames per second) and plays at the capture's own height.
#[derive(Clone, Debug)]
pub struct Retargeted {
    pub clip: Clip,
    pub map: JointMap,
    /// Where the source's world went: the clip's frames, the fixed rotation, the scale and the
    /// moves of the root.
    pub placement: SourcePlacement,
    /// Per part (by [`Part::index`]), the source joint its segment points to.
    pub segment_tips: [Option<usize>; body::PART_COUNT],
}

impl Retargeted {
    /// The first frame was a reference pose (CMU's T-pose) and was left out.
    pub fn skipped_reference_frame(&self) -> bool {
        self.placement.first_frame > 0
    }
}

/// How the source's world maps onto the retargeted clip, so that anything recorded in it
/// (markers of the same capture) can be drawn where the body is.
#[derive(Clone, Debug, PartialEq)]
pub struct SourcePlacement {
    /// The source frame of the clip's first key (1 when a reference pose was left out).
    pub first_frame: usize,
    /// The one fixed rotation from the source's world to ours (its left, up and forward to our
    /// +x, +y and +z).
    pub rotation: Mat3,
    /// Source lengths to ours: the ratio of leg lengths (the root travels scaled by it).
    pub scale: f32,
    /// Per key, the move retargeting gave the root after turning and scaling it: its first
    /// frame over our origin, its height onto the floor it follows.
    pub shifts: Vec<Vec3>,
}

impl SourcePlacement {
    /// Where a point of the source's world at its frame `first_frame + key` is beside that key
    /// of the clip (the root goes exactly where our base is).
    pub fn point(&self, key: usize, p: Vec3) -> Vec3 {
        let shift = self
            .shifts
            .get(key.min(self.shifts.len().saturating_sub(1)))
            .copied()
            .unwrap_or_default();
        self.rotation * p * self.scale + shift
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RetargetError {
    #[error("the motion has no frames")]
    Empty,
    #[error("the frame time must be a positive number of seconds, got {0}")]
    FrameTime(f64),
    #[error("{0}")]
    Skeleton(String),
}

/// Our segment for a part: its own joint to the next joint down the chain (leaf parts have none
/// and follow their source joint's orientation only).
fn segment_child(part: Part) -> Option<Part> {
    Some(match part {
        Part::Torso => Part::Chest,
        Part::Chest => Part::Head,
        Part::LUpperArm => Part::LLowerArm,
        Part::LLowerArm => Part::LHand,
        Part::RUpperArm => Part::RLowerArm,
        Part::RLowerArm => Part::RHand,
        Part::LUpperLeg => Part::LLowerLeg,
        Part::LLowerLeg => Part::LFoot,
        Part::LFoot => Part::LToes,
        Part::RUpperLeg => Part::RLowerLeg,
        Part::RLowerLeg => Part::RFoot,
        Part::RFoot => Part::RToes,
        _ => return None,
    })
}

/// An orthonormal frame with `primary` as its first axis and `secondary` (made perpendicular) as
/// its second; `secondary` is swapped for another axis when the two are nearly parallel.
fn frame_of(primary: Vec3, secondary: Vec3) -> Mat3 {
    let x = primary.normalize_or(Vec3::X);
    let mut helper = secondary;
    if x.cross(helper).length_squared() < 1e-4 {
        helper = if x.y.abs() < 0.9 { Vec3::Y } else { Vec3::Z };
    }
    let z = x.cross(helper).normalize();
    let y = z.cross(x);
    Mat3::from_cols(x, y, z)
}

/// The twist reference for a segment: the body's forward axis, or up for segments along it.
fn twist_reference(direction: Vec3) -> Vec3 {
    if direction.normalize_or(Vec3::Y).z.abs() > 0.8 {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

/// The rotation taking our rest frame of a segment to the source's rest frame of it.
fn rest_correction(ours: Vec3, theirs: Vec3, reference: Vec3) -> Mat3 {
    frame_of(theirs, reference) * frame_of(ours, reference).transpose()
}

struct Setup {
    map: JointMap,
    /// Source world → our world.
    world: Mat3,
    /// Our rest frame → the source's, per part.
    rest: [Mat3; body::PART_COUNT],
    /// Source world length → our length: the ratio of leg lengths.
    scale: f32,
    /// Per part, the source joint its segment points to (see [`segment_tips`]).
    tips: [Option<usize>; body::PART_COUNT],
}

/// The source joint each of our segments points to: the joint mapped to the segment's far end,
/// or, where that joint sits on top of the segment's own (CMU's `Neck` is at `Spine1`), the
/// first joint below it that is not.
fn segment_tips(
    source: &Bvh,
    map: &JointMap,
    rest: &WorldPose,
) -> [Option<usize>; body::PART_COUNT] {
    let skeleton = source.skeleton();
    let mut tips = [None; body::PART_COUNT];
    for part in Part::ALL {
        let (Some(joint), Some(mut tip)) = (
            map.source(part),
            segment_child(part).and_then(|child| map.source(child)),
        ) else {
            continue;
        };
        let at = |j: usize| rest.position(j).unwrap_or_default();
        while at(tip).distance(at(joint)) < 1e-6 * (1.0 + at(joint).length()) {
            match skeleton.children(tip).next() {
                Some(child) => tip = child,
                None => break,
            }
        }
        tips[part.index()] = (at(tip).distance(at(joint)) > 0.0).then_some(tip);
    }
    tips
}

fn hip_line(map: &JointMap, pose: &WorldPose) -> Option<Vec3> {
    let left = pose.position(map.source(Part::LUpperLeg)?)?;
    let right = pose.position(map.source(Part::RUpperLeg)?)?;
    Some(left - right)
}

fn our_rest_directions(posed: &PosedBody) -> [Vec3; body::PART_COUNT] {
    let mut directions = [Vec3::ZERO; body::PART_COUNT];
    for part in Part::ALL {
        if let Some(child) = segment_child(part) {
            directions[part.index()] = posed.joint_position(child) - posed.joint_position(part);
        }
    }
    directions[Part::Base.index()] =
        posed.joint_position(Part::LUpperLeg) - posed.joint_position(Part::RUpperLeg);
    directions
}

fn setup(source: &Bvh, map: JointMap, body: &Body) -> Result<Setup, RetargetError> {
    let rest = source.skeleton().rest_pose();
    let at = |part: Part| map.source(part).and_then(|j| rest.position(j));
    let (Some(base), Some(head), Some(left)) = (
        at(Part::Base),
        at(Part::Head).or(at(Part::Chest)).or(at(Part::Torso)),
        hip_line(&map, &rest),
    ) else {
        return Err(RetargetError::Skeleton(
            "the source skeleton needs a root, a spine or head above it, and two hips".into(),
        ));
    };
    // The source's up is the axis of its world nearest to root → head at rest (files are
    // Y-up or Z-up; a spine that leans at rest must not tilt the floor), its left the hip line
    // across it; they and forward become our +y, +x and +z.
    let spine = head - base;
    let up = [Vec3::X, Vec3::Y, Vec3::Z]
        .into_iter()
        .max_by(|a, b| a.dot(spine).abs().total_cmp(&b.dot(spine).abs()))
        .map(|axis| axis * axis.dot(spine).signum())
        .unwrap_or(Vec3::Y);
    if !(spine.length() > 0.0 && up.dot(spine) > 0.5 * spine.length()) {
        return Err(RetargetError::Skeleton(
            "the source's rest pose does not stand upright (root to head is not along an axis)"
                .into(),
        ));
    }
    let source_axes = frame_of(up, left);
    let (y, x) = (source_axes.x_axis, source_axes.y_axis);
    let world = Mat3::from_cols(x, y, x.cross(y)).transpose();

    let standing = body.pose(&Pose::default());
    let ours = our_rest_directions(&standing);
    let tips = segment_tips(source, &map, &rest);
    let mut corrections = [Mat3::IDENTITY; body::PART_COUNT];
    for part in Part::TOP_DOWN {
        let inherited = part
            .parent()
            .map_or(Mat3::IDENTITY, |p| corrections[p.index()]);
        let theirs = match part {
            Part::Base => hip_line(&map, &rest),
            _ => tips[part.index()]
                .and_then(|tip| rest.position(tip))
                .zip(at(part))
                .map(|(c, j)| c - j),
        };
        corrections[part.index()] = match theirs {
            Some(theirs) if at(part).is_some() => {
                let theirs = world * theirs;
                let ours = ours[part.index()];
                let reference = if part == Part::Base {
                    Vec3::Y
                } else {
                    twist_reference(ours)
                };
                rest_correction(ours, theirs, reference)
            }
            // A leaf, or a part with no source: its rest continues its parent's.
            _ => inherited,
        };
    }

    // Leg lengths, both in their own units: thigh + shank along the segments (a rest pose may
    // splay the legs) + the ankle's height over the lowest point of the foot.
    let up = |p: Vec3| (world * p).y;
    let lowest = rest
        .joints
        .iter()
        .map(|t| t.translation)
        .chain(rest.end_sites.iter().flatten().copied())
        .map(up)
        .fold(f32::INFINITY, f32::min);
    let source_leg = match (at(Part::LUpperLeg), at(Part::LLowerLeg), at(Part::LFoot)) {
        (Some(hip), Some(knee), Some(ankle)) => {
            hip.distance(knee) + knee.distance(ankle) + up(ankle) - lowest
        }
        _ => f32::NAN,
    };
    let joint = |part: Part| standing.joint_position(part);
    let our_leg = joint(Part::LUpperLeg).distance(joint(Part::LLowerLeg))
        + joint(Part::LLowerLeg).distance(joint(Part::LFoot))
        + joint(Part::LFoot).y;
    if !(source_leg.is_finite() && source_leg > 0.0) {
        return Err(RetargetError::Skeleton(
            "the source's left leg (hip, knee, ankle above the foot) has no length at rest".into(),
        ));
    }
    Ok(Setup {
        map,
        world,
        rest: corrections,
        scale: our_leg / source_leg,
        tips,
    })
}

/// Our world orientation of every part at one source frame.
fn part_orientations(
    setup: &Setup,
    frame: &WorldPose,
    ours: &[Vec3; body::PART_COUNT],
) -> [Mat3; body::PART_COUNT] {
    let world_t = setup.world.transpose();
    let mut orientations = [Mat3::IDENTITY; body::PART_COUNT];
    let at = |part: Part| setup.map.source(part).and_then(|j| frame.position(j));
    for part in Part::TOP_DOWN {
        let parent = part
            .parent()
            .map_or(Mat3::IDENTITY, |p| orientations[p.index()]);
        let Some(joint) = setup.map.source(part) else {
            orientations[part.index()] = parent; // at rest relative to its parent
            continue;
        };
        let source_rotation = Mat3::from_quat(frame.orientation(joint).unwrap_or_default());
        let transferred = setup.world * source_rotation * world_t * setup.rest[part.index()];
        let target = match part {
            Part::Base => hip_line(&setup.map, frame),
            _ => setup.tips[part.index()]
                .and_then(|tip| frame.position(tip))
                .zip(at(part))
                .map(|(c, j)| c - j),
        };
        orientations[part.index()] = match target {
            Some(target) => {
                let from = (transferred * ours[part.index()]).normalize_or_zero();
                let to = (setup.world * target).normalize_or_zero();
                Mat3::from_quat(Quat::from_rotation_arc(from, to)) * transferred
            }
            None => transferred,
        };
    }
    orientations
}

/// Degrees of a local rotation in our order (Rx · Ry · Rz), each axis unwrapped to lie within
/// 180° of the previous frame's so interpolation never spins the long way round.
fn local_degrees(local: Mat3, previous: Vec3) -> Vec3 {
    let (x, y, z) = local.to_euler(EulerRot::XYZ);
    let degrees = Vec3::new(x, y, z) * (180.0 / std::f32::consts::PI);
    let unwrap = |value: f32, before: f32| value + 360.0 * ((before - value) / 360.0).round();
    Vec3::new(
        unwrap(degrees.x, previous.x),
        unwrap(degrees.y, previous.y),
        unwrap(degrees.z, previous.z),
    )
}

/// CMU's conversions start with a T-pose reference frame: a jump to frame 1 far larger than
/// any later frame-to-frame motion.
fn first_frame_is_reference(source: &Bvh) -> bool {
    let poses: Vec<WorldPose> = (0..3).filter_map(|f| source.world_pose(f)).collect();
    if source.frame_count() < 4 || poses.len() < 3 {
        return false;
    }
    let largest_move = |a: &WorldPose, b: &WorldPose| {
        a.joints
            .iter()
            .zip(&b.joints)
            .map(|(p, q)| p.translation.distance(q.translation))
            .fold(0.0f32, f32::max)
    };
    let first = largest_move(&poses[0], &poses[1]);
    let next = largest_move(&poses[1], &poses[2]);
    first > 20.0 * next.max(1e-6) && first > 1e-3
}

/// The capture's heights put on our floor. Our feet are not the source's (joint heights, sole
/// thickness), and a lab's floor is seldom exactly level in its own data (CMU's 07_01 rises about
/// 1° along the walk), so the floor is followed as the motion meets it: the lowest point of each
/// frame's neighbourhood of `window` frames (its contacts), smoothed over as many, is put on
/// y = 0, and no frame goes below it. Vertical motion within the window is the capture's own;
/// a flight longer than the window (a high jump) would be flattened.
fn follow_floor(keys: &mut [Keyframe], body: &Body, window: usize) {
    let standing_base = body.pose(&Pose::default()).joint_position(Part::Base).y;
    let mut posed = PosedBody::default();
    let lows: Vec<f32> = keys
        .iter_mut()
        .map(|key| {
            key.pose.translation.y -= standing_base;
            body.pose_into_grounded(&key.pose, Ground::Capture, &mut posed);
            posed.min_y
        })
        .collect();
    let half = window / 2;
    let around = |values: &[f32], i: usize| -> std::ops::Range<usize> {
        i.saturating_sub(half)..(i + half + 1).min(values.len())
    };
    let contacts: Vec<f32> = (0..lows.len())
        .map(|i| {
            lows[around(&lows, i)]
                .iter()
                .copied()
                .fold(f32::INFINITY, f32::min)
        })
        .collect();
    for (i, key) in keys.iter_mut().enumerate() {
        let near = &contacts[around(&contacts, i)];
        let floor = near.iter().sum::<f32>() / near.len().max(1) as f32;
        key.pose.translation.y -= floor.min(lows[i]);
    }
}

/// Retargets every frame of `source` onto `body`.
pub fn retarget(
    source: &Bvh,
    map: JointMap,
    body: &Body,
    name: &str,
) -> Result<Retargeted, RetargetError> {
    let frame_time = source.frame_time();
    if !(frame_time.is_finite() && frame_time > 0.0) {
        return Err(RetargetError::FrameTime(frame_time));
    }
    if source.frame_count() == 0 {
        return Err(RetargetError::Empty);
    }
    let setup = setup(source, map, body)?;
    let first = usize::from(first_frame_is_reference(source));
    let ours = our_rest_directions(&body.pose(&Pose::default()));
    let mut frame = WorldPose::default();
    let mut keys = Vec::with_capacity(source.frame_count() - first);
    let mut origin = None;
    let mut previous = Pose::default();
    let mut scaled_roots = Vec::with_capacity(keys.capacity());
    for index in first..source.frame_count() {
        source.world_pose_into(index, &mut frame);
        let orientations = part_orientations(&setup, &frame, &ours);
        let mut pose = Pose::default();
        for part in Part::ALL {
            let parent = part
                .parent()
                .map_or(Mat3::IDENTITY, |p| orientations[p.index()]);
            let local = parent.transpose() * orientations[part.index()];
            pose.rotations[part.index()] = local_degrees(local, previous.rotations[part.index()]);
        }
        let root = setup.world
            * setup
                .map
                .source(Part::Base)
                .and_then(|j| frame.position(j))
                .unwrap_or_default();
        let origin = *origin.get_or_insert(root);
        pose.translation = (root - Vec3::new(origin.x, 0.0, origin.z)) * setup.scale;
        scaled_roots.push(root * setup.scale);
        previous = pose;
        keys.push(Keyframe {
            time: ((index - first) as f64 * frame_time) as f32,
            pose,
        });
    }
    let frames_per_second = (1.0 / frame_time).round().clamp(1.0, 100_000.0) as u32;
    follow_floor(&mut keys, body, (frames_per_second / 4) as usize);
    // The base stands at its rest height plus the translation (Ground::Capture).
    let standing_base = body.pose(&Pose::default()).joint_position(Part::Base);
    let shifts = keys
        .iter()
        .zip(&scaled_roots)
        .map(|(key, root)| key.pose.translation + Vec3::Y * standing_base.y - *root)
        .collect();
    Ok(Retargeted {
        clip: Clip {
            name: name.to_string(),
            repeat: Repeat::Once,
            keys,
            frame_rate: Some(frames_per_second),
            ground: Ground::Capture,
        },
        map: setup.map,
        placement: SourcePlacement {
            first_frame: first,
            rotation: setup.world,
            scale: setup.scale,
            shifts,
        },
        segment_tips: setup.tips,
    })
}
