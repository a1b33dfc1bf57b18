//! The skin: the body's solids ([`crate::solid`]) blended smoothly across each joint into one
//! signed-distance field, sampled on a grid and contoured by marching tetrahedra (six per grid
//! cube, the Kuhn split, so neighbouring cubes agree on every face). The level set of a
//! piecewise-linear field on a triangulation is a closed manifold, so the mesh is watertight by
//! construction; each triangle is wound so it faces the field's outside. Weights come from the
//! same per-part distances, normals from the welded triangles.

use body::{Body, Part};
use glam::Vec3;

use crate::mesh::{bind_pose, SkinnedMesh};
use crate::solid::{joint_size, pieces, Piece};

/// Grid cells along the standing height: sets the triangle count (about 14 000 for the
/// default body). A software rasterizer's time grows with the triangles (80 cells, 28 000
/// triangles, cost 2.4× the mannequin's pair; docs/BENCHMARKS.md).
const CELLS_PER_STATURE: f32 = 56.0;
/// Smooth blend across a joint, in units of the joint's size. The shoulders blend less, so
/// the skin between arm and chest stays open when the arm hangs beside it.
const JOINT_BLEND: f32 = 1.0;
const SHOULDER_BLEND: f32 = 0.45;
const TRUNK_BLEND: f32 = 0.45;
/// How far past a joint the skin follows both parts, in units of the joint's size.
const WEIGHT_REACH: f32 = 1.3;
/// Crossing points are kept this far (in edge lengths) from the grid points, so no triangle
/// collapses to a point when the field is nearly zero at a grid point.
const EDGE_MARGIN: f32 = 0.04;

/// The smooth skin of `body` in its bind pose: one closed, consistently wound mesh weighted to
/// at most four parts a vertex.
pub fn skin_mesh(body: &Body) -> SkinnedMesh {
    let bind = bind_pose(body);
    let pieces = pieces(body, &bind);
    let grid = Grid::around(&pieces, body.standing_height() / CELLS_PER_STATURE);
    let fields: Vec<PartField> = Part::ALL
        .iter()
        .map(|&part| PartField::sample(&grid, &pieces, part, 2.0 * grid.step + reach(body, part)))
        .collect();
    let (values, nearest) = grid.blend(body, &fields);
    let mut contour = Contour::new(&grid, &values);
    contour.run();
    let Contour {
        positions,
        crossings,
        indices,
        ..
    } = contour;
    let normals = smooth_normals(&positions, &indices);
    let relatives = Relatives::of(body);
    let (joints, weights) = crossings
        .iter()
        .map(|crossing| weights_at(&grid, &fields, &nearest, &relatives, crossing))
        .unzip();
    SkinnedMesh {
        positions: positions.iter().map(|p| p.to_array()).collect(),
        normals,
        indices,
        joints,
        weights,
    }
}

/// The sample points: `dims` points spaced `step` apart from `origin`.
struct Grid {
    origin: Vec3,
    step: f32,
    dims: [usize; 3],
}

impl Grid {
    /// A grid holding every piece with a margin of a few cells (so the outermost points are
    /// outside the body and the contour closes).
    fn around(pieces: &[Piece], step: f32) -> Grid {
        let (lo, hi) = pieces
            .iter()
            .map(|p| p.solid.bounds())
            .fold((Vec3::MAX, Vec3::MIN), |(lo, hi), (a, b)| {
                (lo.min(a), hi.max(b))
            });
        let margin = Vec3::splat(3.0 * step);
        let origin = lo - margin;
        let span = (hi + margin - origin) / step;
        Grid {
            origin,
            step,
            dims: span.to_array().map(|n| n.ceil() as usize + 1),
        }
    }

    fn index(&self, [x, y, z]: [usize; 3]) -> usize {
        (z * self.dims[1] + y) * self.dims[0] + x
    }

    fn point(&self, [x, y, z]: [usize; 3]) -> Vec3 {
        self.origin + Vec3::new(x as f32, y as f32, z as f32) * self.step
    }

    /// The grid points within `pad` of a box, as index ranges per axis (inclusive, exclusive).
    fn span(&self, (lo, hi): (Vec3, Vec3), pad: f32) -> [(usize, usize); 3] {
        let a = (lo - Vec3::splat(pad) - self.origin) / self.step;
        let b = (hi + Vec3::splat(pad) - self.origin) / self.step;
        std::array::from_fn(|i| {
            let start = a[i].floor().max(0.0) as usize;
            let end = (b[i].ceil() as usize + 1).min(self.dims[i]);
            (start.min(end), end)
        })
    }

    /// The blended field: across each joint, the smooth minimum of the two parts' distances;
    /// elsewhere the plain minimum, so parts that only touch (an arm beside the hip) stay apart.
    /// Outside a part's span its distance is [`FAR`], so the smooth minimum differs from the
    /// plain one only where both parts were sampled. Also the part nearest each point.
    fn blend(&self, body: &Body, fields: &[PartField]) -> (Vec<f32>, Vec<Part>) {
        let mut values = vec![FAR; self.dims.iter().product()];
        let mut nearest = vec![Part::Base; values.len()];
        for (field, part) in fields.iter().zip(Part::ALL) {
            for (start, row) in field.rows(field.span) {
                let i = self.index(start);
                let slots = values[i..i + row.len()].iter_mut();
                for ((slot, near), &d) in slots.zip(&mut nearest[i..]).zip(row) {
                    if d < *slot {
                        *slot = d;
                        *near = part;
                    }
                }
            }
        }
        for child in Part::ALL {
            let Some(parent) = child.parent() else {
                continue;
            };
            let k = blend_width(body, child);
            let (a, b) = (&fields[parent.index()], &fields[child.index()]);
            let both: [(usize, usize); 3] = std::array::from_fn(|i| {
                let start = a.span[i].0.max(b.span[i].0);
                (start, a.span[i].1.min(b.span[i].1).max(start))
            });
            for ((start, row_a), (_, row_b)) in a.rows(both).zip(b.rows(both)) {
                let i = self.index(start);
                let slots = values[i..i + row_a.len()].iter_mut();
                for ((slot, &da), &db) in slots.zip(row_a).zip(row_b) {
                    *slot = slot.min(smooth_min(da, db, k));
                }
            }
        }
        (values, nearest)
    }
}

/// How far the skin blends across the joint a part hangs from: the joint's size, except the
/// trunk's joints, which join broad pieces and blend over a fraction of the torso's width.
fn blend_width(body: &Body, part: Part) -> f32 {
    match part {
        Part::Torso | Part::Chest => TRUNK_BLEND * body.size().get(body::Measure::TorsoWidth),
        Part::LUpperArm | Part::RUpperArm => SHOULDER_BLEND * joint_size(body.size(), part),
        _ => JOINT_BLEND * joint_size(body.size(), part),
    }
}

/// The widest blend a part takes part in (its own joint's, or a child's): its distance must be
/// known that far out, or the blend would stop short at the edge of its samples.
fn reach(body: &Body, part: Part) -> f32 {
    Part::ALL
        .into_iter()
        .filter(|&child| child == part || child.parent() == Some(part))
        .filter(|child| child.parent().is_some())
        .map(|child| blend_width(body, child))
        .fold(0.0, f32::max)
}

/// Far outside: the value of grid points no part comes near.
const FAR: f32 = 1e3;

/// The polynomial smooth minimum: equal to `min` where the two differ by more than `k`.
fn smooth_min(a: f32, b: f32, k: f32) -> f32 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// One part's distance (the smooth union of its pieces) at the grid points near it.
struct PartField {
    span: [(usize, usize); 3],
    values: Vec<f32>,
}

impl PartField {
    /// Samples within `pad` of the part's pieces: each piece within `pad` of itself, joined to
    /// the others smoothly (beyond `pad` a piece is far outside and the others decide).
    fn sample(grid: &Grid, pieces: &[Piece], part: Part, pad: f32) -> PartField {
        let own: Vec<&Piece> = pieces.iter().filter(|p| p.part == part).collect();
        let bounds = own
            .iter()
            .map(|p| p.solid.bounds())
            .fold((Vec3::MAX, Vec3::MIN), |(lo, hi), (a, b)| {
                (lo.min(a), hi.max(b))
            });
        let span = grid.span(bounds, pad);
        let mut field = PartField {
            span,
            values: vec![FAR; span.iter().map(|(a, b)| b - a).product()],
        };
        let k = 2.0 * grid.step;
        for piece in own {
            let distance = piece.solid.distance();
            let near = grid.span(piece.solid.bounds(), pad);
            let (x0, x1) = near[0];
            for z in near[2].0..near[2].1 {
                for y in near[1].0..near[1].1 {
                    let i = field.local([x0, y, z]);
                    let start = grid.point([x0, y, z]);
                    for (n, value) in field.values[i..i + (x1 - x0)].iter_mut().enumerate() {
                        let d = distance(start + Vec3::X * (n as f32 * grid.step));
                        *value = smooth_min(*value, d, k);
                    }
                }
            }
        }
        field
    }

    /// The rows (runs along x) of `span`, which lies inside this field's own span: each row's
    /// first grid point and its distances.
    fn rows(&self, span: [(usize, usize); 3]) -> impl Iterator<Item = ([usize; 3], &[f32])> {
        let (x0, x1) = span[0];
        (span[2].0..span[2].1)
            .flat_map(move |z| (span[1].0..span[1].1).map(move |y| [x0, y, z]))
            .map(move |start| {
                let i = self.local(start);
                (start, &self.values[i..i + (x1 - x0)])
            })
    }

    fn local(&self, at: [usize; 3]) -> usize {
        let [w, h] = [
            self.span[0].1 - self.span[0].0,
            self.span[1].1 - self.span[1].0,
        ];
        let [x, y, z] = std::array::from_fn(|i| at[i] - self.span[i].0);
        (z * h + y) * w + x
    }

    fn get(&self, at: [usize; 3]) -> f32 {
        let inside = (0..3).all(|i| at[i] >= self.span[i].0 && at[i] < self.span[i].1);
        if !inside {
            return FAR;
        }
        let [w, h] = [
            self.span[0].1 - self.span[0].0,
            self.span[1].1 - self.span[1].0,
        ];
        let [x, y, z] = std::array::from_fn(|i| at[i] - self.span[i].0);
        self.values[(z * h + y) * w + x]
    }
}

/// Where a mesh vertex lies: on the grid edge from `from` to `to`, a fraction `t` along.
struct Crossing {
    from: [usize; 3],
    to: [usize; 3],
    t: f32,
}

/// Marching tetrahedra over the whole grid.
struct Contour<'a> {
    grid: &'a Grid,
    values: &'a [f32],
    /// Vertex of each crossed grid edge, at lower point index × 8 + direction bits
    /// (`NO_VERTEX` until made).
    vertices: Vec<u32>,
    positions: Vec<Vec3>,
    crossings: Vec<Crossing>,
    indices: Vec<u32>,
}

const NO_VERTEX: u32 = u32::MAX;

/// The six tetrahedra of a cube, as corner bit masks (x = 1, y = 2, z = 4): each walks from
/// corner 0 to corner 7 along one ordering of the axes.
const TETRAHEDRA: [[u8; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

fn offset(corner: u8) -> [usize; 3] {
    [
        corner as usize & 1,
        (corner as usize >> 1) & 1,
        (corner as usize >> 2) & 1,
    ]
}

/// The surface in one tetrahedron with a given set of corners inside: a triangle or a quad,
/// its corners on the edges (inside cube corner, outside cube corner) in order around it, and
/// whether that order must be reversed to face outside. The same for every cube, so it is
/// worked out once per tetrahedron and inside mask.
#[derive(Clone, Copy, Default)]
struct TetCase {
    edges: [(u8, u8); 4],
    len: u8,
    flip: bool,
}

impl TetCase {
    /// `mask` bit k: corner `tet[k]` is inside.
    fn new(tet: [u8; 4], mask: usize) -> TetCase {
        let corners = |inside: usize| -> Vec<u8> {
            (0..4)
                .filter(|k| (mask >> k) & 1 == inside)
                .map(|k| tet[k])
                .collect()
        };
        let (inside, outside) = (corners(1), corners(0));
        // Polygon corners as (inside corner, outside corner) edges, in order around it.
        let edges: &[(usize, usize)] = match inside.len() {
            1 => &[(0, 0), (0, 1), (0, 2)],
            3 => &[(0, 0), (1, 0), (2, 0)],
            2 => &[(0, 0), (0, 1), (1, 1), (1, 0)],
            _ => return TetCase::default(),
        };
        let position = |c: u8| Vec3::from(offset(c).map(|o| o as f32));
        let centre = |set: &[u8]| set.iter().map(|&c| position(c)).sum::<Vec3>() / set.len() as f32;
        // Which way is out: from the inside corners' centre toward the outside corners'.
        let outward = centre(&outside) - centre(&inside);
        // The winding from the edges' midpoints: the crossing points move along the same edges
        // and never make the polygon degenerate, so they wind the same way.
        let midpoint = |(i, o): (usize, usize)| (position(inside[i]) + position(outside[o])) * 0.5;
        let [m0, m1, m2] = [0, 1, 2].map(|k| midpoint(edges[k]));
        let mut case = TetCase {
            len: edges.len() as u8,
            flip: (m1 - m0).cross(m2 - m0).dot(outward) < 0.0,
            ..TetCase::default()
        };
        for (slot, &(i, o)) in edges.iter().enumerate() {
            case.edges[slot] = (inside[i], outside[o]);
        }
        case
    }
}

impl<'a> Contour<'a> {
    fn new(grid: &'a Grid, values: &'a [f32]) -> Contour<'a> {
        Contour {
            grid,
            values,
            vertices: vec![NO_VERTEX; values.len() * 8],
            positions: Vec::new(),
            crossings: Vec::new(),
            indices: Vec::new(),
        }
    }

    fn run(&mut self) {
        let cases: [[TetCase; 16]; 6] =
            std::array::from_fn(|t| std::array::from_fn(|mask| TetCase::new(TETRAHEDRA[t], mask)));
        let [nx, ny, nz] = self.grid.dims;
        let corner_step: [usize; 8] = std::array::from_fn(|c| {
            let [x, y, z] = offset(c as u8);
            (z * ny + y) * nx + x
        });
        for z in 0..nz - 1 {
            for y in 0..ny - 1 {
                for x in 0..nx - 1 {
                    let base = (z * ny + y) * nx + x;
                    let inside = (0..8).fold(0usize, |bits, c| {
                        bits | (usize::from(self.values[base + corner_step[c]] < 0.0) << c)
                    });
                    if inside == 0 || inside == 0xff {
                        continue;
                    }
                    for (t, tet) in TETRAHEDRA.iter().enumerate() {
                        let mask = (0..4).fold(0, |bits, k| bits | ((inside >> tet[k]) & 1) << k);
                        self.polygon([x, y, z], &cases[t][mask]);
                    }
                }
            }
        }
    }

    /// The vertex where the field crosses zero on the edge between two corners of the cube at
    /// `cell` (an inside corner and an outside one).
    fn vertex(&mut self, cell: [usize; 3], corners: (u8, u8)) -> u32 {
        let at = |c: u8| {
            let o = offset(c);
            [cell[0] + o[0], cell[1] + o[1], cell[2] + o[2]]
        };
        let (a, b) = (at(corners.0.min(corners.1)), at(corners.0.max(corners.1)));
        let direction = (corners.0 ^ corners.1) as usize;
        let key = self.grid.index(a) * 8 + direction;
        if self.vertices[key] != NO_VERTEX {
            return self.vertices[key];
        }
        let (va, vb) = (
            self.values[self.grid.index(a)],
            self.values[self.grid.index(b)],
        );
        let t = (va / (va - vb)).clamp(EDGE_MARGIN, 1.0 - EDGE_MARGIN);
        let id = self.positions.len() as u32;
        self.positions
            .push(self.grid.point(a).lerp(self.grid.point(b), t));
        self.crossings.push(Crossing { from: a, to: b, t });
        self.vertices[key] = id;
        id
    }

    fn polygon(&mut self, cell: [usize; 3], case: &TetCase) {
        if case.len == 0 {
            return;
        }
        let mut ids = [0u32; 4];
        let n = case.len as usize;
        for (id, &edge) in ids.iter_mut().zip(&case.edges[..n]) {
            *id = self.vertex(cell, edge);
        }
        let mut triangle = |a: u32, b: u32, c: u32| {
            if case.flip {
                self.indices.extend([a, c, b]);
            } else {
                self.indices.extend([a, b, c]);
            }
        };
        triangle(ids[0], ids[1], ids[2]);
        if case.len == 4 {
            triangle(ids[0], ids[2], ids[3]);
        }
    }
}

/// Vertex normals: the area-weighted sum of the normals of the triangles around each vertex.
fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<[f32; 3]> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for triangle in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| triangle[k] as usize);
        let n = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        for v in [a, b, c] {
            sums[v] += n;
        }
    }
    sums.iter()
        .map(|n| n.normalize_or(Vec3::Y).to_array())
        .collect()
}

/// Each part's relatives in the hierarchy (its parent and children, in [`Part::ALL`]'s order),
/// with how far past their joint the skin follows both.
struct Relatives(Vec<Vec<(Part, f32)>>);

impl Relatives {
    fn of(body: &Body) -> Relatives {
        Relatives(
            Part::ALL
                .iter()
                .map(|&part| {
                    Part::ALL
                        .into_iter()
                        .filter_map(|other| {
                            let joint = if other.parent() == Some(part) {
                                other
                            } else if part.parent() == Some(other) {
                                part
                            } else {
                                return None;
                            };
                            Some((other, WEIGHT_REACH * joint_size(body.size(), joint)))
                        })
                        .collect()
                })
                .collect(),
        )
    }
}

/// A vertex's weights: full for the part whose surface is nearest (the nearer of the parts
/// nearest the edge's two ends), and for the parts it joins (its parent and children) as far
/// as the joint's reach, fading with the difference in distance; the four largest, normalised.
fn weights_at(
    grid: &Grid,
    fields: &[PartField],
    nearest: &[Part],
    relatives: &Relatives,
    crossing: &Crossing,
) -> ([u16; 4], [f32; 4]) {
    let distance = |part: Part| {
        let field = &fields[part.index()];
        let (a, b) = (field.get(crossing.from), field.get(crossing.to));
        a + (b - a) * crossing.t
    };
    let ends = [crossing.from, crossing.to].map(|at| nearest[grid.index(at)]);
    let (d0, nearest) = ends
        .map(|part| (distance(part), part))
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((FAR, Part::Base));
    // The nearest part and at most four relatives (the chest: torso, head and both arms).
    let mut candidates = [(1.0, nearest); 5];
    let mut count = 1;
    for &(other, reach) in &relatives.0[nearest.index()] {
        let w = (1.0 - (distance(other) - d0) / reach).max(0.0);
        if w > 0.0 && count < candidates.len() {
            candidates[count] = (w * w, other);
            count += 1;
        }
    }
    let candidates = &mut candidates[..count];
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let kept = &candidates[..count.min(4)];
    let total: f32 = kept.iter().map(|c| c.0).sum();
    let mut joints = [0u16; 4];
    let mut weights = [0f32; 4];
    for (slot, (w, part)) in kept.iter().enumerate() {
        joints[slot] = part.index() as u16;
        weights[slot] = w / total;
    }
    (joints, weights)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{assert_closed_and_outward, assert_weights_valid};
    use body::{BodySize, Measure};

    fn default_skin() -> (Body, SkinnedMesh) {
        let body = Body::new(BodySize::default());
        let mesh = skin_mesh(&body);
        (body, mesh)
    }

    #[test]
    fn the_skin_is_one_closed_consistently_wound_surface() {
        let (_, mesh) = default_skin();
        assert_weights_valid(&mesh);
        assert_closed_and_outward(&mesh);
        let count = mesh.triangle_count();
        assert!((10_000..=40_000).contains(&count), "{count} triangles");
    }

    #[test]
    fn normals_point_out_of_the_surface() {
        let (_, mesh) = default_skin();
        // Against each triangle's own normal: smooth normals lean, and only the odd sliver's turns.
        let mut against = 0;
        for triangle in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(mesh.positions[triangle[k] as usize]));
            let face = (b - a).cross(c - a);
            for &v in triangle {
                if Vec3::from(mesh.normals[v as usize]).dot(face) < 0.0 {
                    against += 1;
                }
            }
        }
        assert!(
            against * 200 < mesh.indices.len(),
            "{against} corners face inward"
        );
    }

    #[test]
    fn every_part_moves_some_of_the_skin_and_weights_stay_near_their_part() {
        let (body, mesh) = default_skin();
        let bind = bind_pose(&body);
        for part in Part::ALL {
            let owned: Vec<Vec3> = mesh
                .joints
                .iter()
                .zip(&mesh.weights)
                .zip(&mesh.positions)
                .filter(|((j, w), _)| j[0] as usize == part.index() && w[0] > 0.6)
                .map(|(_, p)| Vec3::from(*p))
                .collect();
            assert!(owned.len() > 20, "{part:?}: {} vertices", owned.len());
            // A vertex mostly bound to a part is not far from its joint (within the body's size).
            let joint = bind.joint_position(part);
            let far = owned.iter().map(|p| p.distance(joint)).fold(0.0, f32::max);
            assert!(far < 0.5 * body.standing_height(), "{part:?}: {far}");
        }
    }

    #[test]
    fn the_skin_stands_on_the_floor_within_a_grid_cell_and_is_as_tall_as_the_body() {
        let (body, mesh) = default_skin();
        let (low, high) = mesh
            .positions
            .iter()
            .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
                (lo.min(p[1]), hi.max(p[1]))
            });
        let cell = body.standing_height() / CELLS_PER_STATURE;
        assert!(low.abs() < cell, "lowest {low}");
        assert!(
            (high - body.standing_height()).abs() < 2.0 * cell,
            "highest {high}"
        );
    }

    fn extent(mesh: &SkinnedMesh, axis: usize, part: Part) -> f32 {
        let values = mesh
            .positions
            .iter()
            .zip(&mesh.joints)
            .filter(|(_, j)| j[0] as usize == part.index())
            .map(|(p, _)| p[axis]);
        let (lo, hi) = values.fold((f32::MAX, f32::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        hi - lo
    }

    #[test]
    fn every_dialog_measure_reshapes_the_skin() {
        let (_, base) = default_skin();
        for measure in Measure::DIALOG {
            let mut size = BodySize::default();
            size.set(measure, size.get(measure) * 1.25)
                .expect("a valid measure");
            let mesh = skin_mesh(&Body::new(size));
            let moved = mesh.positions.len() != base.positions.len()
                || mesh
                    .positions
                    .iter()
                    .zip(&base.positions)
                    .any(|(a, b)| (Vec3::from(*a) - Vec3::from(*b)).length() > 1e-3);
            assert!(moved, "{measure} does not reshape the skin");
        }
        // Specific measures act where they should.
        let mut wide = BodySize::default();
        wide.set(Measure::UpLegWidth, 0.3).expect("valid");
        let wider = skin_mesh(&Body::new(wide));
        assert!(extent(&wider, 0, Part::LUpperLeg) > extent(&base, 0, Part::LUpperLeg) * 1.2);
        let mut long = BodySize::default();
        long.set(Measure::LoArmHeight, 0.6).expect("valid");
        let longer = skin_mesh(&Body::new(long));
        assert!(extent(&longer, 1, Part::LLowerArm) > extent(&base, 1, Part::LLowerArm) + 0.15);
    }
}
