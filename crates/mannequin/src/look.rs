//! How the body's surface looks: the smooth skin or the seed's boxes and spheres, as one skinned
//! mesh in the bind pose (crates/skin).

use body::Body;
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

    /// A base colour for the surface (linear RGBA): a skin tone, or the mannequin's grey.
    pub fn colour(self) -> [f32; 4] {
        match self {
            Look::Skin => [0.8, 0.6, 0.5, 1.0],
            Look::Mannequin => [0.6, 0.62, 0.66, 1.0],
        }
    }
}
