//! The BVH data model: a skeleton of joints in file order and the motion as one flat array.

use glam::Vec3;
use std::fmt;

/// How deep joints may nest (a root is depth 1). Real skeletons are under 30 deep; the cap keeps
/// hostile files from making the written text quadratic in size.
pub const MAX_DEPTH: usize = 256;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
    Z,
}

/// One column of the motion: a position (in the file's length unit) or a rotation (degrees)
/// along or about one axis of the joint's parent frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    Position(Axis),
    Rotation(Axis),
}

impl Channel {
    /// The six channels in the order files usually list a root's.
    pub const ALL: [Channel; 6] = [
        Channel::Position(Axis::X),
        Channel::Position(Axis::Y),
        Channel::Position(Axis::Z),
        Channel::Rotation(Axis::X),
        Channel::Rotation(Axis::Y),
        Channel::Rotation(Axis::Z),
    ];

    /// The keyword in a `CHANNELS` line, e.g. `Zrotation`.
    pub fn keyword(self) -> &'static str {
        match self {
            Channel::Position(Axis::X) => "Xposition",
            Channel::Position(Axis::Y) => "Yposition",
            Channel::Position(Axis::Z) => "Zposition",
            Channel::Rotation(Axis::X) => "Xrotation",
            Channel::Rotation(Axis::Y) => "Yrotation",
            Channel::Rotation(Axis::Z) => "Zrotation",
        }
    }

    /// Reads a channel keyword, in any letter case (as Blender does).
    pub fn from_keyword(word: &str) -> Option<Channel> {
        Channel::ALL
            .into_iter()
            .find(|c| c.keyword().eq_ignore_ascii_case(word))
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}

/// A joint of the file's skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    name: String,
    parent: Option<usize>,
    offset: Vec3,
    channels: Vec<Channel>,
    channel_start: usize,
    end_site: Option<Vec3>,
}

impl Joint {
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The parent's index (always lower than this joint's); `None` for a root.
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }
    /// Where the joint sits in its parent's frame at rest.
    pub fn offset(&self) -> Vec3 {
        self.offset
    }
    /// The joint's channels in the order the file lists them (and the rotations compose).
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }
    /// The joint's first column in a frame of the motion.
    pub fn channel_start(&self) -> usize {
        self.channel_start
    }
    /// The End Site's offset in this joint's frame, if the file gives one.
    pub fn end_site(&self) -> Option<Vec3> {
        self.end_site
    }
    /// This joint's values within one frame of the motion.
    pub fn values<'a>(&self, frame: &'a [f32]) -> &'a [f32] {
        let end = self.channel_start + self.channels.len();
        frame.get(self.channel_start..end).unwrap_or(&[])
    }
}

/// Why a skeleton or motion cannot be a BVH.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("joint name {name:?} is not usable in a BVH file: {why}")]
    BadName { name: String, why: &'static str },
    #[error("joint `{name}` names parent {parent}, but there are only {joints} joints")]
    UnknownParent {
        name: String,
        parent: usize,
        joints: usize,
    },
    #[error(
        "joint `{name}` cannot follow `{last}` under parent `{parent}`: joints are listed depth-first, \
         as in the file, so a joint's parent is the previous joint or one of its ancestors"
    )]
    NotDepthFirst {
        name: String,
        parent: String,
        last: String,
    },
    #[error("joint `{name}` is nested {depth} deep; at most {MAX_DEPTH} levels are accepted")]
    TooDeep { name: String, depth: usize },
    #[error("joint `{name}` lists channel {channel} twice")]
    RepeatedChannel { name: String, channel: Channel },
    #[error("joint `{name}` has a second End Site; a joint has at most one")]
    SecondEndSite { name: String },
    #[error("there is no joint {joint} (the skeleton has {joints})")]
    NoSuchJoint { joint: usize, joints: usize },
    #[error("joint `{name}`: {what} is not a finite number")]
    NotFinite { name: String, what: &'static str },
    #[error("the skeleton has no joints")]
    NoJoints,
    #[error("no joint has channels, so the file can carry no motion")]
    NoChannels,
    #[error("{values} motion values are not whole frames of {channels} channels")]
    PartFrame { values: usize, channels: usize },
    #[error("motion value {index} (frame {frame}, column {column}) is not a finite number")]
    NotFiniteValue {
        index: usize,
        frame: usize,
        column: usize,
    },
    #[error("the frame time {seconds} s is not a positive finite number of seconds")]
    BadFrameTime { seconds: f64 },
}

/// The joints of a file, in file order (depth-first: parents before children, each joint's
/// subtree contiguous), with the motion columns assigned in that order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Skeleton {
    joints: Vec<Joint>,
    channel_count: usize,
}

impl Skeleton {
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a joint and returns its index. `parent` is `None` for a root, else the previous
    /// joint or one of its ancestors (the file's depth-first order).
    pub fn add_joint(
        &mut self,
        name: &str,
        parent: Option<usize>,
        offset: Vec3,
        channels: &[Channel],
    ) -> Result<usize, ModelError> {
        check_name(name)?;
        if !offset.is_finite() {
            return Err(ModelError::NotFinite {
                name: name.to_owned(),
                what: "the offset",
            });
        }
        for (i, channel) in channels.iter().enumerate() {
            if channels[..i].contains(channel) {
                return Err(ModelError::RepeatedChannel {
                    name: name.to_owned(),
                    channel: *channel,
                });
            }
        }
        if let Some(parent) = parent {
            self.check_parent(name, parent)?;
        }
        let depth = self.depth(parent) + 1;
        if depth > MAX_DEPTH {
            return Err(ModelError::TooDeep {
                name: name.to_owned(),
                depth,
            });
        }
        self.joints.push(Joint {
            name: name.to_owned(),
            parent,
            offset,
            channels: channels.to_vec(),
            channel_start: self.channel_count,
            end_site: None,
        });
        self.channel_count += channels.len();
        Ok(self.joints.len() - 1)
    }

    /// Gives `joint` its End Site (the end of its bone when it has no child).
    pub fn set_end_site(&mut self, joint: usize, offset: Vec3) -> Result<(), ModelError> {
        let joints = self.joints.len();
        let target = self
            .joints
            .get_mut(joint)
            .ok_or(ModelError::NoSuchJoint { joint, joints })?;
        if !offset.is_finite() {
            return Err(ModelError::NotFinite {
                name: target.name.clone(),
                what: "the End Site offset",
            });
        }
        if target.end_site.is_some() {
            return Err(ModelError::SecondEndSite {
                name: target.name.clone(),
            });
        }
        target.end_site = Some(offset);
        Ok(())
    }

    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    pub fn joint(&self, index: usize) -> Option<&Joint> {
        self.joints.get(index)
    }

    /// The first joint of that name (names are usually unique; files do not promise it).
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The joints whose parent is `joint`, in file order.
    pub fn children(&self, joint: usize) -> impl Iterator<Item = usize> + '_ {
        self.joints
            .iter()
            .enumerate()
            .skip(joint + 1)
            .filter(move |(_, j)| j.parent == Some(joint))
            .map(|(i, _)| i)
    }

    /// Values in one frame of the motion.
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }

    /// Levels from the root down to `joint` (a root is 1; `None` is 0).
    fn depth(&self, mut joint: Option<usize>) -> usize {
        let mut depth = 0;
        while let Some(j) = joint {
            depth += 1;
            joint = self.joints.get(j).and_then(|j| j.parent);
        }
        depth
    }

    fn check_parent(&self, name: &str, parent: usize) -> Result<(), ModelError> {
        let Some(parent_joint) = self.joints.get(parent) else {
            return Err(ModelError::UnknownParent {
                name: name.to_owned(),
                parent,
                joints: self.joints.len(),
            });
        };
        // Depth-first order: the parent is on the path from a root to the last joint.
        let last = self.joints.len() - 1;
        let mut on_path = Some(last);
        while let Some(j) = on_path {
            if j == parent {
                return Ok(());
            }
            on_path = self.joints.get(j).and_then(|j| j.parent);
        }
        Err(ModelError::NotDepthFirst {
            name: name.to_owned(),
            parent: parent_joint.name.clone(),
            last: self
                .joints
                .get(last)
                .map(|j| j.name.clone())
                .unwrap_or_default(),
        })
    }
}

/// A name must survive being written on a `JOINT` line and read back.
fn check_name(name: &str) -> Result<(), ModelError> {
    let why = if name.is_empty() {
        Some("it is empty")
    } else if name.chars().any(char::is_control) {
        Some("it holds a control character (a line break, a tab, …)")
    } else if name.trim() != name {
        Some("it starts or ends with white space")
    } else if name.ends_with('{') {
        Some("it ends with `{`, which would open the joint's block")
    } else {
        None
    };
    match why {
        Some(why) => Err(ModelError::BadName {
            name: name.to_owned(),
            why,
        }),
        None => Ok(()),
    }
}

/// A whole BVH file: the skeleton, the frame time and the motion, frame-major (frame `f`'s
/// values are `motion[f * channels .. (f + 1) * channels]`, in the skeleton's column order).
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    skeleton: Skeleton,
    frame_time: f64,
    motion: Vec<f32>,
}

impl Bvh {
    /// Checks the parts fit: joints with channels, whole frames, finite values, a positive
    /// frame time in seconds.
    pub fn new(skeleton: Skeleton, frame_time: f64, motion: Vec<f32>) -> Result<Bvh, ModelError> {
        let channels = skeleton.channel_count;
        if skeleton.joints.is_empty() {
            return Err(ModelError::NoJoints);
        }
        if channels == 0 {
            return Err(ModelError::NoChannels);
        }
        if !(frame_time.is_finite() && frame_time > 0.0) {
            return Err(ModelError::BadFrameTime {
                seconds: frame_time,
            });
        }
        if !motion.len().is_multiple_of(channels) {
            return Err(ModelError::PartFrame {
                values: motion.len(),
                channels,
            });
        }
        if let Some(index) = motion.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::NotFiniteValue {
                index,
                frame: index / channels,
                column: index % channels,
            });
        }
        Ok(Bvh {
            skeleton,
            frame_time,
            motion,
        })
    }

    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    pub fn joints(&self) -> &[Joint] {
        &self.skeleton.joints
    }

    /// Seconds between frames.
    pub fn frame_time(&self) -> f64 {
        self.frame_time
    }

    pub fn frame_count(&self) -> usize {
        self.motion.len() / self.skeleton.channel_count
    }

    /// Values per frame.
    pub fn channel_count(&self) -> usize {
        self.skeleton.channel_count
    }

    /// All frames, frame-major.
    pub fn motion(&self) -> &[f32] {
        &self.motion
    }

    /// One frame's values, in column order.
    pub fn frame(&self, frame: usize) -> Option<&[f32]> {
        let channels = self.skeleton.channel_count;
        let start = frame.checked_mul(channels)?;
        self.motion.get(start..start.checked_add(channels)?)
    }

    pub fn frames(&self) -> std::slice::ChunksExact<'_, f32> {
        self.motion.chunks_exact(self.skeleton.channel_count)
    }

    pub fn into_parts(self) -> (Skeleton, f64, Vec<f32>) {
        (self.skeleton, self.frame_time, self.motion)
    }
}
