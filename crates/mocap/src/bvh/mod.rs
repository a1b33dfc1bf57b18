//! The BVH (Biovision Hierarchy) format: `HIERARCHY` (a tree of joints with offsets and
//! channels) then `MOTION` (a frame count, a frame time and one value per channel per frame).

mod kinematics;
mod model;
mod number;
mod read;
mod scan;
mod write;

pub use kinematics::{Transform, WorldPose};
pub use model::{Axis, Bvh, Channel, Joint, ModelError, Skeleton, MAX_DEPTH};
pub use read::{read, read_file, Found, Problem, ReadError};
pub use scan::Position;
