//! Motion-capture files and retargeting. The BVH format: a reader that streams any BVH (any
//! channel order, 0 to 6 channels on any joint, End Sites, any line ends) into a compact model,
//! the file's own forward kinematics, and a writer. On top of it: which source joint drives
//! which part of ours ([`JointMap`]), retargeting a capture onto a `Body` of any size into an
//! animation clip, and any clip back out as BVH on our skeleton. Nothing of rendering.

pub mod bvh;
pub mod export;
pub mod joint_map;
pub mod retarget;

pub use bvh::{
    read, read_file, Axis, Bvh, Channel, Found, Joint, ModelError, Position, Problem, ReadError,
    Skeleton, Transform, WorldPose, MAX_DEPTH,
};
pub use export::clip_to_bvh;
pub use joint_map::{JointMap, MapError};
pub use retarget::{retarget, RetargetError, Retargeted, SourcePlacement};
