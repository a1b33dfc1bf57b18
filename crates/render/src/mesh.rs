//! Vertex data of the unit shapes: a cube with flat faces and a UV sphere. Every triangle is
//! counter-clockwise seen from outside the shape, so back faces can be culled.

/// Position and normal, as the scene shader's vertex input expects.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

pub(crate) struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

/// The cube [-1, 1]³: four vertices per face so each face has its own normal.
pub(crate) fn cube() -> Mesh {
    let mut vertices = Vec::with_capacity(24);
    let mut indices = Vec::with_capacity(36);
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut normal = [0.0; 3];
            normal[axis] = sign;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = vertices.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let mut position = [0.0; 3];
                position[axis] = sign;
                position[u] = a;
                position[v] = b;
                vertices.push(Vertex { position, normal });
            }
            // The quad runs counter-clockwise about +axis; on the negative side, reverse it.
            let quad = if sign > 0.0 {
                [0, 1, 2, 0, 2, 3]
            } else {
                [0, 2, 1, 0, 3, 2]
            };
            indices.extend(quad.map(|i| base + i));
        }
    }
    Mesh { vertices, indices }
}

/// The unit sphere from `rings` latitude bands and `segments` longitude slices.
pub(crate) fn sphere(rings: u32, segments: u32) -> Mesh {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for ring in 0..=rings {
        let theta = std::f32::consts::PI * ring as f32 / rings as f32;
        for segment in 0..=segments {
            let phi = std::f32::consts::TAU * segment as f32 / segments as f32;
            let p = [
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            ];
            vertices.push(Vertex {
                position: p,
                normal: p,
            });
        }
    }
    let row = segments + 1;
    for ring in 0..rings {
        for segment in 0..segments {
            let a = ring * row + segment;
            let b = a + row;
            // The triangles touching a pole would have no area: leave them out.
            if ring > 0 {
                indices.extend([a, a + 1, b]);
            }
            if ring + 1 < rings {
                indices.extend([a + 1, b + 1, b]);
            }
        }
    }
    Mesh { vertices, indices }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle has an area, and its normal (by the right-hand rule) points away from
    /// the centre.
    fn assert_outward_winding(mesh: &Mesh) {
        for triangle in mesh.indices.chunks_exact(3) {
            let p: Vec<glam::Vec3> = triangle
                .iter()
                .map(|&i| glam::Vec3::from(mesh.vertices[i as usize].position))
                .collect();
            let normal = (p[1] - p[0]).cross(p[2] - p[0]);
            let centre = (p[0] + p[1] + p[2]) / 3.0;
            assert!(normal.length() > 1e-5, "degenerate triangle {triangle:?}");
            assert!(normal.dot(centre) > 0.0, "inward triangle {triangle:?}");
        }
    }

    #[test]
    fn triangles_wind_counter_clockwise_seen_from_outside() {
        assert_outward_winding(&cube());
        assert_outward_winding(&sphere(8, 12));
    }

    #[test]
    fn cube_spans_the_unit_box_with_outward_normals() {
        let mesh = cube();
        assert_eq!(mesh.vertices.len(), 24);
        assert_eq!(mesh.indices.len(), 36);
        for v in &mesh.vertices {
            assert!(v.position.iter().all(|c| c.abs() == 1.0));
            let outward: f32 = (0..3).map(|i| v.position[i] * v.normal[i]).sum();
            assert_eq!(outward, 1.0);
        }
    }

    #[test]
    fn sphere_vertices_lie_on_the_unit_sphere() {
        let mesh = sphere(8, 12);
        for v in &mesh.vertices {
            let r: f32 = v.position.iter().map(|c| c * c).sum::<f32>().sqrt();
            assert!((r - 1.0).abs() < 1e-5);
        }
        assert!(mesh
            .indices
            .iter()
            .all(|&i| (i as usize) < mesh.vertices.len()));
    }
}
