//! The skinned mesh: plain arrays, one entry per vertex, as a GPU or a glTF file wants them.

use body::{Axis, Body, Part, Pose, PosedBody, PART_COUNT};

/// One joint per body part, indexed by [`Part::index`].
pub const JOINT_COUNT: usize = PART_COUNT;

/// A triangle mesh in the bind pose with up to four joint weights a vertex.
///
/// Triangles are counter-clockwise seen from outside. `joints[v][k]` is a part index (see the
/// crate docs) with weight `weights[v][k]`; a vertex's weights are ≥ 0 and sum to 1, unused
/// slots have weight 0 and joint 0.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SkinnedMesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    pub joints: Vec<[u16; 4]>,
    pub weights: Vec<[f32; 4]>,
}

impl SkinnedMesh {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Adds a vertex bound rigidly to one part.
    pub(crate) fn push_rigid(&mut self, position: [f32; 3], normal: [f32; 3], part: Part) {
        self.positions.push(position);
        self.normals.push(normal);
        self.joints.push([part.index() as u16, 0, 0, 0]);
        self.weights.push([1.0, 0.0, 0.0, 0.0]);
    }
}

/// How far the arms are raised sideways in the bind pose, degrees: enough that a hanging hand
/// is well clear of the thigh, so the skin never joins them (a join would stretch into a web
/// whenever the arm moves away).
const BIND_ABDUCTION_DEG: f32 = 10.0;

/// The pose a mesh is built in: the body standing on the floor with every angle 0 but the
/// shoulders', which hold the arms a little away from the body.
pub fn bind_pose(body: &Body) -> PosedBody {
    let mut pose = Pose::default();
    pose.set_angle(Part::LUpperArm, Axis::Z, BIND_ABDUCTION_DEG);
    pose.set_angle(Part::RUpperArm, Axis::Z, -BIND_ABDUCTION_DEG);
    body.pose(&pose)
}
