//! The person: the seed's 15-part skeleton grown to 18 parts (chest and toes), sizes and profiles, joint limits, forward
//! kinematics and ground contact. Plain data, no rendering.
//!
//! Conventions (DESIGN.md §2): right-handed, +y up, floor at y = 0, the body faces +z and its
//! left side is +x; angles in degrees; see [`pose::Pose`] for the rotation order.

pub mod kinematics;
pub mod limits;
pub mod pose;
pub mod profile;
pub mod size;
pub mod skeleton;
pub mod source;

pub use kinematics::{Body, Ground, PosedBody, PosedPrimitive, Shape};
pub use limits::{JointLimit, JointLimits, Range};
pub use pose::Pose;
pub use profile::{Profile, ProfileError};
pub use size::{BodySize, Measure};
pub use skeleton::{Axis, Joint, Part, Side, JOINT_COUNT, PART_COUNT};
pub use source::{read_bytes, read_text, InputError};
