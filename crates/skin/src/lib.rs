//! The body's surface as one skinned triangle mesh: positions and normals in the bind pose,
//! each vertex weighted to at most four of the body's parts, ready to be deformed by a pose.
//! It knows people (crates/body), not Vulkan.
//!
//! # Joints
//!
//! A mesh's joint index `j` is the body's part index: joint `j` is [`body::Part::ALL`]`[j]`
//! (`Part::index`), so there are [`JOINT_COUNT`] (= [`body::PART_COUNT`], 18) joints and a
//! joint's parent is its part's parent (the base is the root). A joint's transform is its part's
//! world frame: the bind pose is [`bind_pose`] (the body standing with every angle 0, grounded
//! on y = 0), so a joint's inverse bind matrix is `bind_pose(body).parts[j].inverse()`.
//!
//! # Meshes
//!
//! - [`mannequin_mesh`]: the boxes and spheres of today's look, each rigidly bound to its part.
//! - [`skin_mesh`]: a smooth closed skin over the whole body, blended across the joints.
//!
//! # Deformation
//!
//! [`joint_motions`] gives each joint's motion from the bind pose as a [`DualQuat`]; [`deform`]
//! applies dual-quaternion skinning on the CPU (the reference for the renderer's vertex shader,
//! shaders/skinned.wgsl), [`ground`] puts the deformed surface's lowest point on y = 0.

mod mannequin;
mod mesh;
mod skinning;
mod solid;
mod surface;

pub use mannequin::mannequin_mesh;
pub use mesh::{bind_pose, SkinnedMesh, JOINT_COUNT};
pub use skinning::{blend, bounds, deform, ground, joint_motions, DualQuat};
pub use surface::skin_mesh;

#[cfg(test)]
mod test_support;
