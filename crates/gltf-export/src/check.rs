//! The scene checked and put in the form the format requires: unit normals and quaternions,
//! each vertex's influences distinct, sorted and summing to 1 (unused slots joint 0, weight 0),
//! rotations along a motion kept on one hemisphere (so LINEAR interpolation takes the short
//! way), and the inverse bind matrices of the rest pose.

use crate::{Scene, Values};
use glam::{Mat4, Quat, Vec3};

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("the mesh has no triangles")]
    NoTriangles,
    #[error("the mesh has {count} indices, expected a multiple of 3 (whole triangles)")]
    PartialTriangle { count: usize },
    #[error("the mesh has {vertices} positions but {count} {attribute}")]
    AttributeCount {
        attribute: &'static str,
        vertices: usize,
        count: usize,
    },
    #[error(
        "index {position} of the mesh is {index}, expected less than {vertices} (the vertex count)"
    )]
    IndexOutOfRange {
        position: usize,
        index: u32,
        vertices: usize,
    },
    #[error("colour {at} is {colour:?}, expected RGBA components from 0 to 1")]
    Colour { at: usize, colour: [f32; 4] },
    #[error("{what} {at} is not a finite number")]
    NotFinite { what: &'static str, at: usize },
    #[error("{what} {at} has length 0, expected a direction")]
    ZeroLength { what: &'static str, at: usize },
    #[error("vertex {vertex} names joint {joint}, expected less than {joints} (the joint count)")]
    JointOutOfRange {
        vertex: usize,
        joint: u16,
        joints: usize,
    },
    #[error("vertex {vertex} has weights {weights:?}, expected non-negative weights, not all 0")]
    BadWeights { vertex: usize, weights: [f32; 4] },
    #[error("the skeleton has no joints")]
    NoJoints,
    #[error("the skeleton has {count} joints, at most {} fit a 16-bit joint index", u16::MAX as usize + 1)]
    TooManyJoints { count: usize },
    #[error("joint {joint} (\"{name}\") has parent {parent}, expected less than {joints}")]
    ParentOutOfRange {
        joint: usize,
        name: String,
        parent: usize,
        joints: usize,
    },
    #[error("joint {joint} (\"{name}\") is its own ancestor, expected a tree")]
    Cycle { joint: usize, name: String },
    #[error(
        "the animation's frame rate is {0}, expected a finite number of frames per second above 0"
    )]
    FrameRate(f32),
    #[error("the animation has {0} frames, expected at least 1")]
    NoFrames(usize),
    #[error("animation channel {channel} drives joint {joint}, expected less than {joints}")]
    ChannelJoint {
        channel: usize,
        joint: usize,
        joints: usize,
    },
    #[error("animation channel {channel} has {count} values, expected one per frame ({frames})")]
    ChannelLength {
        channel: usize,
        count: usize,
        frames: usize,
    },
    #[error("the file would be {0} bytes, more than a glTF file can hold (4 GiB)")]
    TooLarge(u64),
    #[error("writing the glTF document: {0}")]
    Json(#[from] serde_json::Error),
}

/// What [`check`] made of a scene.
pub(crate) struct Checked {
    pub normals: Vec<[f32; 3]>,
    pub joints: Vec<[u16; 4]>,
    pub weights: Vec<[f32; 4]>,
    pub rest_rotations: Vec<[f32; 4]>,
    pub inverse_bind: Vec<[f32; 16]>,
    /// One per animation channel, in order.
    pub channels: Vec<Values>,
}

pub(crate) fn check(scene: &Scene) -> Result<Checked, ExportError> {
    let mesh = &scene.mesh;
    let vertices = mesh.positions.len();
    if mesh.indices.is_empty() {
        return Err(ExportError::NoTriangles);
    }
    if !mesh.indices.len().is_multiple_of(3) {
        return Err(ExportError::PartialTriangle {
            count: mesh.indices.len(),
        });
    }
    for (attribute, count) in [
        ("normals", mesh.normals.len()),
        ("joint sets", mesh.joints.len()),
        ("weight sets", mesh.weights.len()),
        ("colours", mesh.colours.map_or(vertices, <[_]>::len)),
    ] {
        if count != vertices {
            return Err(ExportError::AttributeCount {
                attribute,
                vertices,
                count,
            });
        }
    }
    if let Some((position, &index)) = mesh
        .indices
        .iter()
        .enumerate()
        .find(|(_, &index)| index as usize >= vertices)
    {
        return Err(ExportError::IndexOutOfRange {
            position,
            index,
            vertices,
        });
    }
    finite("position", mesh.positions.iter().flatten().copied(), 3)?;
    if let Some((at, colour)) = mesh
        .colours
        .into_iter()
        .flatten()
        .enumerate()
        .find(|(_, c)| !c.iter().all(|v| (0.0..=1.0).contains(v)))
    {
        return Err(ExportError::Colour {
            at,
            colour: *colour,
        });
    }
    let normals = mesh
        .normals
        .iter()
        .enumerate()
        .map(|(at, n)| unit(Vec3::from(*n), "normal", at).map(|n| n.to_array()))
        .collect::<Result<_, _>>()?;
    let joint_count = check_skeleton(scene)?;
    let (joints, weights) = influences(mesh.joints, mesh.weights, joint_count)?;
    let rest_rotations = scene
        .joints
        .iter()
        .enumerate()
        .map(|(at, joint)| unit_quaternion(joint.rotation, "joint rotation", at))
        .collect::<Result<Vec<_>, _>>()?;
    let inverse_bind = inverse_bind_matrices(scene, &rest_rotations);
    let channels = match scene.animation {
        Some(animation) => check_animation(animation, joint_count)?,
        None => Vec::new(),
    };
    Ok(Checked {
        normals,
        joints,
        weights,
        rest_rotations: rest_rotations.iter().map(|q| q.to_array()).collect(),
        inverse_bind,
        channels,
    })
}

fn check_skeleton(scene: &Scene) -> Result<usize, ExportError> {
    let count = scene.joints.len();
    if count == 0 {
        return Err(ExportError::NoJoints);
    }
    if count > u16::MAX as usize + 1 {
        return Err(ExportError::TooManyJoints { count });
    }
    for (index, joint) in scene.joints.iter().enumerate() {
        if let Some(parent) = joint.parent.filter(|&parent| parent >= count) {
            return Err(ExportError::ParentOutOfRange {
                joint: index,
                name: joint.name.clone(),
                parent,
                joints: count,
            });
        }
    }
    // Every chain up reaches a root within `count` steps, or it loops.
    for (index, joint) in scene.joints.iter().enumerate() {
        let mut at = joint.parent;
        for _ in 0..count {
            at = at.and_then(|parent| scene.joints[parent].parent);
        }
        if at.is_some() {
            return Err(ExportError::Cycle {
                joint: index,
                name: joint.name.clone(),
            });
        }
    }
    finite(
        "joint translation",
        scene.joints.iter().flat_map(|j| j.translation),
        3,
    )?;
    Ok(count)
}

/// Joint indices and weights, one set a vertex.
type Influences = (Vec<[u16; 4]>, Vec<[f32; 4]>);

/// Each vertex's influences merged by joint, strongest first, normalised; unused slots 0.
fn influences(
    joints: &[[u16; 4]],
    weights: &[[f32; 4]],
    joint_count: usize,
) -> Result<Influences, ExportError> {
    let mut out_joints = Vec::with_capacity(joints.len());
    let mut out_weights = Vec::with_capacity(joints.len());
    for (vertex, (names, values)) in joints.iter().zip(weights).enumerate() {
        let bad = || ExportError::BadWeights {
            vertex,
            weights: *values,
        };
        if values.iter().any(|w| !w.is_finite() || *w < 0.0) {
            return Err(bad());
        }
        let mut merged: Vec<(u16, f32)> = Vec::with_capacity(4);
        for (&joint, &weight) in names.iter().zip(values) {
            if weight == 0.0 {
                continue;
            }
            if joint as usize >= joint_count {
                return Err(ExportError::JointOutOfRange {
                    vertex,
                    joint,
                    joints: joint_count,
                });
            }
            match merged.iter_mut().find(|(j, _)| *j == joint) {
                Some((_, w)) => *w += weight,
                None => merged.push((joint, weight)),
            }
        }
        let total: f32 = merged.iter().map(|(_, w)| w).sum();
        if total <= 0.0 || !total.is_finite() {
            return Err(bad());
        }
        merged.sort_by(|a, b| b.1.total_cmp(&a.1));
        let mut slot_joints = [0u16; 4];
        let mut slot_weights = [0f32; 4];
        for (slot, (joint, weight)) in merged.iter().enumerate() {
            slot_joints[slot] = *joint;
            slot_weights[slot] = weight / total;
        }
        // The rounding left over goes to the strongest, so the sum is 1 as nearly as f32 allows.
        slot_weights[0] = 1.0 - slot_weights[1..].iter().sum::<f32>();
        out_joints.push(slot_joints);
        out_weights.push(slot_weights);
    }
    Ok((out_joints, out_weights))
}

/// The inverse of each joint's rest world transform (column-major, as glTF stores them).
fn inverse_bind_matrices(scene: &Scene, rest_rotations: &[Quat]) -> Vec<[f32; 16]> {
    let local = |i: usize| {
        Mat4::from_rotation_translation(rest_rotations[i], Vec3::from(scene.joints[i].translation))
    };
    (0..scene.joints.len())
        .map(|i| {
            // Up the chain (a tree: checked), composing parents on the left.
            let mut m = local(i);
            let mut at = scene.joints[i].parent;
            while let Some(parent) = at {
                m = local(parent) * m;
                at = scene.joints[parent].parent;
            }
            let mut inverse = m.inverse();
            // Exactly affine: the format requires the last row to be (0, 0, 0, 1).
            inverse.x_axis.w = 0.0;
            inverse.y_axis.w = 0.0;
            inverse.z_axis.w = 0.0;
            inverse.w_axis.w = 1.0;
            inverse.to_cols_array()
        })
        .collect()
}

fn check_animation(
    animation: &crate::Animation,
    joints: usize,
) -> Result<Vec<Values>, ExportError> {
    if !(animation.frame_rate.is_finite() && animation.frame_rate > 0.0) {
        return Err(ExportError::FrameRate(animation.frame_rate));
    }
    let frames = animation.frame_count;
    if frames == 0 {
        return Err(ExportError::NoFrames(frames));
    }
    animation
        .channels
        .iter()
        .enumerate()
        .map(|(channel, c)| {
            if c.joint >= joints {
                return Err(ExportError::ChannelJoint {
                    channel,
                    joint: c.joint,
                    joints,
                });
            }
            let count = match &c.values {
                Values::Translation(v) => v.len(),
                Values::Rotation(v) => v.len(),
            };
            if count != frames {
                return Err(ExportError::ChannelLength {
                    channel,
                    count,
                    frames,
                });
            }
            Ok(match &c.values {
                Values::Translation(v) => {
                    finite("animated translation", v.iter().flatten().copied(), 3)?;
                    Values::Translation(v.clone())
                }
                Values::Rotation(v) => Values::Rotation(continuous_rotations(v)?),
            })
        })
        .collect()
}

/// Unit quaternions, each on the same hemisphere as the one before.
fn continuous_rotations(values: &[[f32; 4]]) -> Result<Vec<[f32; 4]>, ExportError> {
    let mut previous = Quat::IDENTITY;
    values
        .iter()
        .enumerate()
        .map(|(at, &q)| {
            let mut q = unit_quaternion(q, "animated rotation", at)?;
            if q.dot(previous) < 0.0 {
                q = -q;
            }
            previous = q;
            Ok(q.to_array())
        })
        .collect()
}

fn unit(v: Vec3, what: &'static str, at: usize) -> Result<Vec3, ExportError> {
    if !v.is_finite() {
        return Err(ExportError::NotFinite { what, at });
    }
    v.try_normalize()
        .ok_or(ExportError::ZeroLength { what, at })
}

fn unit_quaternion(q: [f32; 4], what: &'static str, at: usize) -> Result<Quat, ExportError> {
    let q = glam::Vec4::from(q);
    if !q.is_finite() {
        return Err(ExportError::NotFinite { what, at });
    }
    q.try_normalize()
        .map(Quat::from_vec4)
        .ok_or(ExportError::ZeroLength { what, at })
}

/// The first non-finite value, reported by its item (`width` numbers an item).
fn finite(
    what: &'static str,
    values: impl Iterator<Item = f32>,
    width: usize,
) -> Result<(), ExportError> {
    match values.enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, _)) => Err(ExportError::NotFinite {
            what,
            at: index / width,
        }),
        None => Ok(()),
    }
}
