//! Skinned meshes: one triangle mesh whose vertices follow up to four joints each, deformed in
//! the vertex shader by dual-quaternion skinning from per-frame joint motions. Generic: the
//! renderer knows joints by index, never what they are.

use std::sync::Arc;

use ash::vk;
use glam::Vec3;

use crate::context::Context;
use crate::error::{RenderError, Result};
use crate::memory::Buffer;
use crate::renderer::{as_bytes, host_buffer};

/// Joints one skinned draw may use.
pub const MAX_JOINTS: usize = 64;
/// Skinned draws in one scene.
pub const MAX_SKINNED_DRAWS: usize = 8;

/// A mesh's vertex arrays (equal lengths) and triangles, counter-clockwise seen from outside.
/// `joints[v][k]` weighs `weights[v][k]`; weights are ≥ 0 and sum to 1.
#[derive(Clone, Copy, Debug)]
pub struct SkinnedMeshData<'a> {
    pub positions: &'a [[f32; 3]],
    pub normals: &'a [[f32; 3]],
    pub joints: &'a [[u16; 4]],
    pub weights: &'a [[f32; 4]],
    pub indices: &'a [u32],
}

/// The vertex as the skinned pipeline reads it (48 bytes, no padding).
#[repr(C)]
#[derive(Clone, Copy)]
pub(crate) struct SkinnedVertex {
    position: [f32; 3],
    normal: [f32; 3],
    joints: [u16; 4],
    weights: [f32; 4],
}

/// A skinned mesh on the GPU. Drop it only once the GPU is done with the frames that drew it.
pub struct SkinnedMesh {
    pub(crate) vertices: Buffer,
    pub(crate) indices: Buffer,
    pub(crate) index_count: u32,
    joint_count: usize,
}

impl std::fmt::Debug for SkinnedMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SkinnedMesh")
            .field("index_count", &self.index_count)
            .field("joint_count", &self.joint_count)
            .finish()
    }
}

/// Meshes are compared by identity: two handles to one upload are the same mesh.
impl PartialEq for SkinnedMesh {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self, other)
    }
}

impl SkinnedMesh {
    /// Checks and uploads a mesh.
    pub fn new(ctx: &Context, data: &SkinnedMeshData<'_>) -> Result<Arc<SkinnedMesh>> {
        let n = data.positions.len();
        let bad = |reason: String| Err(RenderError::BadMesh(reason));
        if [data.normals.len(), data.joints.len(), data.weights.len()] != [n; 3] {
            return bad(format!(
                "{n} positions but {} normals, {} joint sets and {} weight sets",
                data.normals.len(),
                data.joints.len(),
                data.weights.len()
            ));
        }
        if data.indices.is_empty() || !data.indices.len().is_multiple_of(3) {
            return bad(format!(
                "{} indices do not make triangles",
                data.indices.len()
            ));
        }
        if let Some(i) = data.indices.iter().find(|&&i| i as usize >= n) {
            return bad(format!("index {i} names no vertex (there are {n})"));
        }
        let joint_count = data
            .joints
            .iter()
            .flatten()
            .map(|&j| j as usize + 1)
            .max()
            .unwrap_or(0);
        if joint_count > MAX_JOINTS {
            return bad(format!(
                "joint {} is past the {MAX_JOINTS} a mesh may use",
                joint_count - 1
            ));
        }
        let vertices: Vec<SkinnedVertex> = (0..n)
            .map(|v| SkinnedVertex {
                position: data.positions[v],
                normal: data.normals[v],
                joints: data.joints[v],
                weights: data.weights[v],
            })
            .collect();
        let upload = |what, bytes: &[u8], usage| host_buffer(ctx, what, bytes, usage);
        Ok(Arc::new(SkinnedMesh {
            vertices: upload(
                "skinned vertices",
                as_bytes(&vertices),
                vk::BufferUsageFlags::VERTEX_BUFFER,
            )?,
            indices: upload(
                "skinned indices",
                as_bytes(data.indices),
                vk::BufferUsageFlags::INDEX_BUFFER,
            )?,
            index_count: data.indices.len() as u32,
            joint_count,
        }))
    }

    /// How many joints the mesh's weights name (the highest index + 1).
    pub fn joint_count(&self) -> usize {
        self.joint_count
    }
}

/// One skinned mesh drawn in a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedDraw {
    pub mesh: Arc<SkinnedMesh>,
    /// Each joint's motion from the mesh's bind pose as a unit dual quaternion: the real part
    /// (x, y, z, w), then the dual part (½ · translation · real). At least
    /// `mesh.joint_count()`, at most [`MAX_JOINTS`].
    pub motions: Vec<[[f32; 4]; 2]>,
    /// Linear RGBA per joint; a vertex takes its joints' colours blended by its weights.
    pub colors: Vec<[f32; 4]>,
    /// World box holding the deformed mesh (lowest corner, highest corner): for the depth range.
    pub bounds: [Vec3; 2],
}

/// One draw's joint block as the shader's uniform `Joints` reads it.
pub(crate) const JOINT_BLOCK: usize = MAX_JOINTS * 3 * 16;

impl SkinnedDraw {
    pub(crate) fn check(&self) -> Result<()> {
        let needed = self.mesh.joint_count();
        let (motions, colors) = (self.motions.len(), self.colors.len());
        if motions < needed || colors < needed || motions > MAX_JOINTS || colors > MAX_JOINTS {
            return Err(RenderError::BadMesh(format!(
                "the mesh uses {needed} joints; the draw gives {motions} motions and {colors} \
                 colours (at most {MAX_JOINTS})"
            )));
        }
        Ok(())
    }

    /// The draw's joint block: real parts, dual parts, colours, each `MAX_JOINTS` vec4s.
    pub(crate) fn joint_block(&self) -> Vec<[f32; 4]> {
        let mut block = vec![[0.0; 4]; MAX_JOINTS * 3];
        for (j, [real, dual]) in self.motions.iter().enumerate() {
            block[j] = *real;
            block[MAX_JOINTS + j] = *dual;
        }
        for (j, color) in self.colors.iter().enumerate() {
            block[2 * MAX_JOINTS + j] = *color;
        }
        block
    }
}
