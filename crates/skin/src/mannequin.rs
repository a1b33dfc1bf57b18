//! Today's look as a mesh: every box and sphere of the body (`Body::part_primitives`) placed in
//! the bind pose, each bound rigidly to its part. For exporters; the renderer draws the
//! mannequin look from instanced primitives.

use body::{Body, PosedPrimitive, Shape};
use glam::{Mat3, Vec3};

use crate::mesh::{bind_pose, SkinnedMesh};

/// Latitude bands and longitude slices of a sphere: the renderer's own tessellation density.
const SPHERE_RINGS: u32 = 12;
const SPHERE_SEGMENTS: u32 = 24;

/// The mannequin's boxes and spheres as one mesh in the bind pose: flat-shaded boxes (four
/// vertices a face) and smooth spheres, each a closed shell bound with weight 1 to its part.
pub fn mannequin_mesh(body: &Body) -> SkinnedMesh {
    let posed = bind_pose(body);
    let mut mesh = SkinnedMesh::default();
    for primitive in body.place_primitives(&posed) {
        match primitive.shape {
            Shape::Box => push_box(&mut mesh, &primitive),
            Shape::Sphere => push_sphere(&mut mesh, &primitive),
        }
    }
    mesh
}

/// Places a unit-shape point and normal by the primitive's transform (normals by the inverse
/// transpose, so squashed spheres keep normals perpendicular to their surface).
struct Placement {
    matrix: glam::Affine3A,
    normal_matrix: Mat3,
}

impl Placement {
    fn new(primitive: &PosedPrimitive) -> Placement {
        Placement {
            matrix: primitive.transform,
            normal_matrix: Mat3::from(primitive.transform.matrix3)
                .inverse()
                .transpose(),
        }
    }

    fn point(&self, p: Vec3) -> [f32; 3] {
        self.matrix.transform_point3(p).to_array()
    }

    fn normal(&self, n: Vec3) -> [f32; 3] {
        (self.normal_matrix * n).normalize_or_zero().to_array()
    }
}

/// The cube [-1, 1]³: four vertices a face, each quad counter-clockwise about its outward axis.
fn push_box(mesh: &mut SkinnedMesh, primitive: &PosedPrimitive) {
    let place = Placement::new(primitive);
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let normal =
                Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
            // (u, v, normal) is right-handed for sign +1; swapping u and v flips it for −1.
            let (mut u, mut v) = (Vec3::ZERO, Vec3::ZERO);
            u[(axis + 1) % 3] = 1.0;
            v[(axis + 2) % 3] = 1.0;
            if sign < 0.0 {
                std::mem::swap(&mut u, &mut v);
            }
            let base = mesh.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let corner = normal + u * a + v * b;
                mesh.push_rigid(place.point(corner), place.normal(normal), primitive.part);
            }
            mesh.indices.extend([0, 1, 2, 0, 2, 3].map(|i| base + i));
        }
    }
}

/// The unit sphere with one vertex at each pole, so the shell is closed.
fn push_sphere(mesh: &mut SkinnedMesh, primitive: &PosedPrimitive) {
    let place = Placement::new(primitive);
    let base = mesh.positions.len() as u32;
    let mut push = |p: Vec3| mesh.push_rigid(place.point(p), place.normal(p), primitive.part);
    push(Vec3::Y);
    for ring in 1..SPHERE_RINGS {
        let theta = std::f32::consts::PI * ring as f32 / SPHERE_RINGS as f32;
        for segment in 0..SPHERE_SEGMENTS {
            let phi = std::f32::consts::TAU * segment as f32 / SPHERE_SEGMENTS as f32;
            push(Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ));
        }
    }
    push(-Vec3::Y);
    let (rings, segments) = (SPHERE_RINGS, SPHERE_SEGMENTS);
    let ring_start = |ring: u32| base + 1 + (ring - 1) * segments;
    let south = base + 1 + (rings - 1) * segments;
    for s in 0..segments {
        let next = (s + 1) % segments;
        mesh.indices
            .extend([base, ring_start(1) + s, ring_start(1) + next]);
        for ring in 1..rings - 1 {
            let (a, b) = (ring_start(ring), ring_start(ring + 1));
            mesh.indices
                .extend([a + s, b + s, b + next, a + s, b + next, a + next]);
        }
        let last = ring_start(rings - 1);
        mesh.indices.extend([last + s, south, last + next]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{assert_closed_and_outward, assert_weights_valid};
    use body::{BodySize, Part};

    #[test]
    fn every_primitive_is_a_closed_outward_shell_bound_to_its_part() {
        let body = Body::new(BodySize::default());
        let mesh = mannequin_mesh(&body);
        assert_weights_valid(&mesh);
        let spheres = body
            .part_primitives()
            .iter()
            .filter(|p| p.shape == Shape::Sphere)
            .count();
        let boxes = body.part_primitives().len() - spheres;
        let sphere_vertices = (2 + (SPHERE_RINGS - 1) * SPHERE_SEGMENTS) as usize;
        assert_eq!(mesh.vertex_count(), boxes * 24 + spheres * sphere_vertices);
        assert_eq!(
            mesh.triangle_count(),
            boxes * 12 + spheres * (2 * SPHERE_SEGMENTS * (SPHERE_RINGS - 1)) as usize
        );
        // Boxes repeat corners per face (flat normals), so check closure on positions.
        assert_closed_and_outward(&mesh);
        // Every part is in the mesh.
        for part in Part::ALL {
            assert!(
                mesh.joints.iter().any(|j| j[0] as usize == part.index()),
                "{part:?}"
            );
        }
    }

    #[test]
    fn the_mesh_stands_on_the_floor_and_is_as_tall_as_the_body() {
        let body = Body::new(BodySize::default());
        let mesh = mannequin_mesh(&body);
        let (low, high) = mesh
            .positions
            .iter()
            .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
                (lo.min(p[1]), hi.max(p[1]))
            });
        assert!(low.abs() < 1e-5, "lowest {low}");
        assert!(
            (high - body.standing_height()).abs() < 1e-5,
            "highest {high}"
        );
    }
}
