//! Motion-capture files. Today the BVH format: a reader that streams any BVH (any channel
//! order, 0 to 6 channels on any joint, End Sites, any line ends) into a compact model, the
//! file's own forward kinematics, and a writer. It knows nothing of our body: retargeting onto
//! a `Body` is built on top of this model.

pub mod bvh;

pub use bvh::{
    read, read_file, Axis, Bvh, Channel, Found, Joint, ModelError, Position, Problem, ReadError,
    Skeleton, Transform, WorldPose, MAX_DEPTH,
};
