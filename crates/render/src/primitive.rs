//! What the renderer draws: a list of solid primitives and an optional floor. It knows
//! nothing about bodies.

use glam::{Mat4, Vec3};

use crate::skinned::SkinnedDraw;
use crate::stereo::{DepthRange, StereoCamera};

/// A unit shape: the cube [-1, 1]³ or the sphere of radius 1 about the origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Shape {
    Box,
    Sphere,
}

/// One shape placed in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    pub shape: Shape,
    /// Maps the unit shape into world space.
    pub transform: Mat4,
    /// Linear RGBA (not sRGB); alpha is ignored (everything is opaque).
    pub color: [f32; 4],
}

/// A square floor whose top face is the plane y = 0, centred under the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floor {
    /// Half the side of the square, world units.
    pub half_extent: f32,
    /// Linear RGBA.
    pub color: [f32; 4],
    /// Side of a checker cell, world units (0 = plain). The cells are fixed in the world, so a
    /// floor that moves with its subject still shows the subject travelling over it.
    pub checker: f32,
    /// World x and z of the square's centre.
    pub centre: [f32; 2],
}

impl Default for Floor {
    fn default() -> Self {
        Floor {
            half_extent: 3.0,
            color: [0.45, 0.45, 0.45, 1.0],
            checker: 0.5,
            centre: [0.0, 0.0],
        }
    }
}

/// Thickness of the floor slab below y = 0, so it is solid from any side.
const FLOOR_THICKNESS: f32 = 0.05;

impl Floor {
    /// The floor as a box primitive.
    pub fn primitive(&self) -> Primitive {
        Primitive {
            shape: Shape::Box,
            transform: Mat4::from_translation(Vec3::new(
                self.centre[0],
                -FLOOR_THICKNESS * 0.5,
                self.centre[1],
            )) * Mat4::from_scale(Vec3::new(
                self.half_extent,
                FLOOR_THICKNESS * 0.5,
                self.half_extent,
            )),
            color: self.color,
        }
    }
}

/// Everything drawn in one image.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub primitives: Vec<Primitive>,
    /// Skinned meshes, drawn after the primitives.
    pub skinned: Vec<SkinnedDraw>,
    pub floor: Option<Floor>,
    /// Linear RGBA clear colour. The seed used a dark grey rather than black: less ghosting.
    pub background: [f32; 4],
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            primitives: Vec::new(),
            skinned: Vec::new(),
            floor: Some(Floor::default()),
            background: [0.035, 0.035, 0.04, 1.0],
        }
    }
}

impl Scene {
    /// The world z range of what `camera` sees: every primitive (from the corners of its
    /// transformed unit cube, which holds the sphere too) and skinned mesh (the corners of its
    /// bounds) after the camera's turn, and the
    /// floor from its far edge to where the lower edge of the view meets it. `None` for an
    /// empty scene.
    pub fn depth_range(&self, camera: &StereoCamera) -> Option<DepthRange> {
        let turn = camera.world_to_stage();
        let corners = self.primitives.iter().flat_map(|p| {
            let matrix = turn * p.transform;
            (0..8).map(move |i| {
                let corner = Vec3::new(
                    if i & 1 == 0 { -1.0 } else { 1.0 },
                    if i & 2 == 0 { -1.0 } else { 1.0 },
                    if i & 4 == 0 { -1.0 } else { 1.0 },
                );
                matrix.transform_point3(corner).z
            })
        });
        let skinned = self.skinned.iter().flat_map(|draw| {
            let [lo, hi] = draw.bounds;
            (0..8).map(move |i| {
                let corner = Vec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                );
                turn.transform_point3(corner).z
            })
        });
        let floor = self.floor.iter().flat_map(|floor| {
            // The turned square's farthest corner, and the nearest floor point in view.
            let [x, z] = floor.centre;
            let h = floor.half_extent;
            let (far, near) = [(-h, -h), (-h, h), (h, -h), (h, h)]
                .iter()
                .map(|(dx, dz)| turn.transform_point3(Vec3::new(x + dx, 0.0, z + dz)).z)
                .fold((f32::MAX, f32::MIN), |(lo, hi), z| (lo.min(z), hi.max(z)));
            let lowest_ray = (camera.vertical_fov_deg.to_radians() * 0.5).tan();
            let nearest_seen = camera.camera_distance - camera.height.max(0.0) / lowest_ray;
            [far, nearest_seen.min(near)]
        });
        corners
            .chain(skinned)
            .chain(floor)
            .fold(None, |range: Option<DepthRange>, z| {
                Some(match range {
                    None => DepthRange {
                        nearest_z: z,
                        farthest_z: z,
                    },
                    Some(r) => DepthRange {
                        nearest_z: r.nearest_z.max(z),
                        farthest_z: r.farthest_z.min(z),
                    },
                })
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_top_is_at_y_zero() {
        let floor = Floor::default().primitive();
        let top = floor.transform.transform_point3(Vec3::new(0.3, 1.0, -0.2));
        assert!(top.y.abs() < 1e-6);
        let bottom = floor.transform.transform_point3(Vec3::new(0.0, -1.0, 0.0));
        assert!(bottom.y < 0.0);
    }

    #[test]
    fn depth_range_turns_with_the_world() {
        let scene = Scene {
            primitives: vec![Primitive {
                shape: Shape::Box,
                transform: Mat4::from_translation(Vec3::new(2.0, 1.0, 0.0))
                    * Mat4::from_scale(Vec3::splat(0.5)),
                color: [1.0; 4],
            }],
            floor: None,
            ..Scene::default()
        };
        let camera = StereoCamera::default();
        let straight = scene.depth_range(&camera).unwrap();
        assert!((straight.nearest_z - 0.5).abs() < 1e-5);
        assert!((straight.farthest_z + 0.5).abs() < 1e-5);
        // Turned 90° about y, x = +2 goes to z = −2.
        let turned = scene
            .depth_range(&StereoCamera {
                turn_deg: 90.0,
                ..camera
            })
            .unwrap();
        assert!((turned.nearest_z + 1.5).abs() < 1e-5, "{turned:?}");
        assert!(Scene {
            primitives: vec![],
            floor: None,
            ..Scene::default()
        }
        .depth_range(&camera)
        .is_none());
    }

    #[test]
    fn the_floor_counts_only_where_it_is_seen() {
        let camera = StereoCamera::default();
        let range = Scene::default().depth_range(&camera).unwrap();
        let half_fov = (camera.vertical_fov_deg.to_radians() * 0.5).tan();
        let seen = camera.camera_distance - camera.height / half_fov;
        assert!((range.nearest_z - seen).abs() < 1e-4);
        // The square's far edge, or its far corner once turned by 45°.
        assert!((range.farthest_z + 3.0).abs() < 1e-4);
        let turned = StereoCamera {
            turn_deg: 45.0,
            ..camera
        };
        let range = Scene::default().depth_range(&turned).unwrap();
        assert!((range.farthest_z + 3.0 * std::f32::consts::SQRT_2).abs() < 1e-4);
        // A floor that follows its subject is measured where it is.
        let moved = Scene {
            floor: Some(Floor {
                centre: [0.0, -2.0],
                ..Floor::default()
            }),
            ..Scene::default()
        };
        let range = moved.depth_range(&camera).unwrap();
        assert!((range.farthest_z + 5.0).abs() < 1e-4);
    }
}
