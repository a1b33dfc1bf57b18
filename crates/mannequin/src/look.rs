//! How the body's surface looks: the smooth skin or the seed's boxes and spheres, as one skinned
//! mesh in the bind pose (crates/skin).

use body::{Body, Ground, Part, PosedBody};
use skin::SkinnedMesh;

#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Look {
    /// A smooth closed skin over the whole body, blended across the joints.
    #[default]
    Skin,
    /// The seed's look: a box per part and a sphere per joint.
    Mannequin,
}

impl Look {
    pub fn mesh(self, body: &Body) -> SkinnedMesh {
        match self {
            Look::Skin => skin::skin_mesh(body),
            Look::Mannequin => skin::mannequin_mesh(body),
        }
    }

    /// Places a posed body as this look stands: the skin's deformed surface (dual-quaternion
    /// skinned, as the renderer draws it) with its lowest point on the floor when the motion
    /// grounds by contact; the mannequin exactly as the body grounds its boxes and spheres.
    pub fn ground(
        self,
        mesh: &SkinnedMesh,
        bind: &PosedBody,
        ground: Ground,
        posed: &mut PosedBody,
    ) {
        if self == Look::Skin && ground == Ground::Contact {
            skin::ground(mesh, bind, posed);
        }
    }

    /// The surface's base colour (linear RGBA): a skin tone, or white under the mannequin's
    /// vertex colours.
    pub fn colour(self) -> [f32; 4] {
        match self {
            // Saturated enough to stand apart from the grey floor (the render tests find the
            // body by its colour).
            Look::Skin => [0.62, 0.33, 0.22, 1.0],
            Look::Mannequin => [1.0; 4],
        }
    }

    /// Vertex colours for a mesh of this look: the mannequin's parts coloured as the renderer
    /// colours their boxes (each vertex by its part); none for the skin.
    pub fn vertex_colours(self, mesh: &SkinnedMesh) -> Option<Vec<[f32; 4]>> {
        match self {
            Look::Skin => None,
            Look::Mannequin => Some(
                mesh.joints
                    .iter()
                    .map(|joints| {
                        let part = Part::ALL[usize::from(joints[0])];
                        crate::scene::primitive_color(part, render::Shape::Box)
                    })
                    .collect(),
            ),
        }
    }
}
