//! The seed's walk as the render benches draw it.

use body::{Body, Shape as BodyShape};
use render::{Primitive, Scene, Shape};

/// One walk cycle at the seed's 20 frames per key interval.
pub const FRAMES: u64 = 160;

/// The walk's frames on `body` as the mannequin's boxes and spheres, all in `color` (colours
/// cost nothing here).
pub fn mannequin_walk(body: &Body, color: [f32; 4]) -> Vec<Scene> {
    let clip = animation::Clip::seed_walk();
    (0..FRAMES)
        .map(|frame| {
            let posed = body.pose(&clip.sample_frame(frame, 20));
            Scene {
                primitives: body
                    .place_primitives(&posed)
                    .map(|p| Primitive {
                        shape: match p.shape {
                            BodyShape::Box => Shape::Box,
                            BodyShape::Sphere => Shape::Sphere,
                        },
                        transform: p.transform.into(),
                        color,
                    })
                    .collect(),
                ..Scene::default()
            }
        })
        .collect()
}
