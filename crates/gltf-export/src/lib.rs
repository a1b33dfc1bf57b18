//! glTF 2.0 export of a skinned mesh, its skeleton and an animation, from plain data: vertex
//! arrays with up to four joint influences each, a joint hierarchy with rest local transforms,
//! and per-frame local rotations and translations sampled at a frame rate. It knows nothing of
//! people; the caller names the joints and says what they are.
//!
//! Written as a binary `.glb` ([`Container::Binary`]) or a `.gltf` whose buffer is embedded as a
//! base64 data URI ([`Container::Embedded`]: one self-contained file, so it is written, moved
//! and replaced whole, like the `.glb`). The document itself is built with `gltf-json`.
//!
//! What the file holds: one mesh (POSITION, NORMAL, JOINTS_0, WEIGHTS_0, triangle indices, one
//! material, COLOR_0 when given), one skin over every joint (inverse bind matrices from the rest transforms: the
//! mesh is given in the rest pose), one node per joint in the given order (node `i` is joint
//! `i`) and a mesh node at the scene's root, and at most one animation whose channels sample
//! every frame (LINEAR).

mod buffer;
mod check;
mod container;
mod document;

pub use check::ExportError;

/// Triangles in the rest (bind) pose, with the joints that move each vertex. All arrays but
/// `indices` have one entry per vertex.
#[derive(Clone, Copy, Debug)]
pub struct Mesh<'a> {
    pub positions: &'a [[f32; 3]],
    /// Unit normals (normalised again on export).
    pub normals: &'a [[f32; 3]],
    /// Three vertex indices per triangle, counter-clockwise seen from outside.
    pub indices: &'a [u32],
    /// Indices into the joint list.
    pub joints: &'a [[u16; 4]],
    /// Non-negative; a vertex's weights are normalised to sum to 1 on export, a joint named
    /// twice is merged.
    pub weights: &'a [[f32; 4]],
    /// Optional vertex colours, linear RGBA in [0, 1] (COLOR_0, multiplied by the material's).
    pub colours: Option<&'a [[f32; 4]]>,
}

/// A joint of the skeleton: a node with its rest transform relative to its parent (for a root,
/// to the scene).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    /// Another joint of the list (the joints form a tree or a forest, in any order).
    pub parent: Option<usize>,
    pub translation: [f32; 3],
    /// A unit quaternion `[x, y, z, w]` (normalised again on export).
    pub rotation: [f32; 4],
}

/// A motion: values of some joints' local transforms at every frame, frame `i` at `i /
/// frame_rate` seconds. Joints and properties without a channel keep their rest value.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    pub name: String,
    /// Frames per second.
    pub frame_rate: f32,
    pub frame_count: usize,
    pub channels: Vec<Channel>,
}

/// One joint's property over every frame of an [`Animation`].
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub joint: usize,
    pub values: Values,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Local translations, one per frame.
    Translation(Vec<[f32; 3]>),
    /// Local rotations as quaternions `[x, y, z, w]`, one per frame.
    Rotation(Vec<[f32; 4]>),
}

/// Everything one file holds.
#[derive(Clone, Copy, Debug)]
pub struct Scene<'a> {
    /// Names the scene, the mesh and its node.
    pub name: &'a str,
    pub mesh: Mesh<'a>,
    pub joints: &'a [Joint],
    pub animation: Option<&'a Animation>,
    /// The material's base colour, linear RGBA.
    pub colour: [f32; 4],
}

/// How the file is packed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Container {
    /// `.glb`: a JSON chunk and a binary chunk in one file.
    Binary,
    /// `.gltf`: JSON with the buffer embedded as a base64 data URI.
    Embedded,
}

impl Container {
    /// The container a file name asks for: `.glb` or `.gltf` (any case).
    pub fn from_extension(extension: &str) -> Option<Container> {
        if extension.eq_ignore_ascii_case("glb") {
            Some(Container::Binary)
        } else if extension.eq_ignore_ascii_case("gltf") {
            Some(Container::Embedded)
        } else {
            None
        }
    }
}

/// The file's bytes, after checking the scene (a [`ExportError`] names what is wrong and where).
pub fn export(scene: &Scene, container: Container) -> Result<Vec<u8>, ExportError> {
    let checked = check::check(scene)?;
    let (root, binary) = document::build(scene, &checked)?;
    container::pack(root, binary, container)
}

#[cfg(test)]
mod tests;
