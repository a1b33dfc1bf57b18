//! Checks shared by the mesh tests: valid weights, closed and consistently wound shells.

use std::collections::HashMap;

use glam::Vec3;

use crate::mesh::SkinnedMesh;

pub fn assert_weights_valid(mesh: &SkinnedMesh) {
    let n = mesh.vertex_count();
    assert_eq!(mesh.normals.len(), n);
    assert_eq!(mesh.joints.len(), n);
    assert_eq!(mesh.weights.len(), n);
    assert!(mesh.indices.iter().all(|&i| (i as usize) < n));
    for (v, (w, j)) in mesh.weights.iter().zip(&mesh.joints).enumerate() {
        let sum: f32 = w.iter().sum();
        assert!((sum - 1.0).abs() < 1e-5, "vertex {v}: weights sum to {sum}");
        for k in 0..4 {
            assert!(w[k] >= 0.0, "vertex {v}: weight {}", w[k]);
            assert!(
                (j[k] as usize) < crate::JOINT_COUNT,
                "vertex {v}: joint {}",
                j[k]
            );
            if w[k] == 0.0 {
                assert_eq!(j[k], 0, "vertex {v}: an unused slot names joint 0");
            }
        }
        let normal = Vec3::from(mesh.normals[v]);
        assert!(
            (normal.length() - 1.0).abs() < 1e-4,
            "vertex {v}: normal {normal}"
        );
    }
}

/// Vertices of one joint at the same place (to 1e-6) as one, so flat-shaded corners count as
/// shared while touching shells of different parts stay apart.
fn welded(mesh: &SkinnedMesh) -> Vec<u32> {
    let mut ids = HashMap::new();
    mesh.positions
        .iter()
        .zip(&mesh.joints)
        .map(|(p, joints)| {
            let key = (p.map(|c| (c * 1e6).round() as i64), *joints);
            let next = ids.len() as u32;
            *ids.entry(key).or_insert(next)
        })
        .collect()
}

/// Every edge is shared by exactly two triangles that run it in opposite directions (closed,
/// consistently wound, no triangle without area), and every connected shell encloses a positive
/// volume (wound counter-clockwise seen from outside).
pub fn assert_closed_and_outward(mesh: &SkinnedMesh) {
    let id = welded(mesh);
    let triangles: Vec<[u32; 3]> = mesh
        .indices
        .chunks_exact(3)
        .map(|t| [id[t[0] as usize], id[t[1] as usize], id[t[2] as usize]])
        .collect();
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for (t, tri) in triangles.iter().enumerate() {
        assert!(
            tri[0] != tri[1] && tri[1] != tri[2] && tri[2] != tri[0],
            "triangle {t} is degenerate"
        );
        for k in 0..3 {
            let edge = (tri[k], tri[(k + 1) % 3]);
            assert!(
                directed.insert(edge, t).is_none(),
                "edge {edge:?} run twice the same way"
            );
        }
    }
    for &(a, b) in directed.keys() {
        assert!(
            directed.contains_key(&(b, a)),
            "edge ({a}, {b}) has one triangle"
        );
    }
    // Shells: triangles joined through shared edges.
    let mut shell: Vec<usize> = (0..triangles.len()).collect();
    fn root(shell: &mut [usize], mut t: usize) -> usize {
        while shell[t] != t {
            shell[t] = shell[shell[t]];
            t = shell[t];
        }
        t
    }
    for (&(a, b), &t) in &directed {
        let other = directed[&(b, a)];
        let (ra, rb) = (root(&mut shell, t), root(&mut shell, other));
        shell[ra] = rb;
    }
    let mut volumes: HashMap<usize, f32> = HashMap::new();
    for (t, triangle) in mesh.indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(mesh.positions[triangle[k] as usize]));
        *volumes.entry(root(&mut shell, t)).or_default() += a.dot(b.cross(c)) / 6.0;
    }
    for (shell, volume) in volumes {
        assert!(volume > 0.0, "shell of triangle {shell} encloses {volume}");
    }
}
