//! Dual-quaternion skinning (Kavan et al. 2007), the reference the renderer's vertex shader
//! follows: each joint's motion from the bind pose as a unit dual quaternion, blended per vertex
//! by its weights (flipped into one hemisphere), normalised, then applied. Unlike blending
//! matrices it keeps the limb's section through bends and twists (no "candy wrapper").

use body::PosedBody;
use glam::{Affine3A, Quat, Vec3, Vec4};

use crate::mesh::{SkinnedMesh, JOINT_COUNT};

/// A rigid motion as a unit dual quaternion `real + ε·dual`: `real` the rotation, `dual` =
/// ½·translation·real. Stored as two (x, y, z, w) quaternions, as the shader reads them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualQuat {
    pub real: Quat,
    pub dual: Quat,
}

impl DualQuat {
    pub const IDENTITY: DualQuat = DualQuat {
        real: Quat::IDENTITY,
        dual: Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
    };

    /// The motion of a rigid affine map (its linear part a rotation).
    pub fn from_rigid(motion: &Affine3A) -> DualQuat {
        let real = Quat::from_mat3a(&motion.matrix3).normalize();
        let t = motion.translation;
        let dual = Quat::from_xyzw(t.x, t.y, t.z, 0.0) * real * 0.5;
        DualQuat { real, dual }
    }

    /// The two quaternions as the shader's `vec4`s: real, then dual.
    pub fn to_array(self) -> [[f32; 4]; 2] {
        [self.real.to_array(), self.dual.to_array()]
    }

    pub fn translation(self) -> Vec3 {
        let (r, d) = (Vec4::from(self.real), Vec4::from(self.dual));
        2.0 * (r.w * d.truncate() - d.w * r.truncate() + r.truncate().cross(d.truncate()))
    }

    pub fn transform_point(self, p: Vec3) -> Vec3 {
        self.real * p + self.translation()
    }
}

/// Each joint's motion from the bind pose to `posed`: `posed.parts[j] · bind.parts[j]⁻¹`.
pub fn joint_motions(bind: &PosedBody, posed: &PosedBody) -> [DualQuat; JOINT_COUNT] {
    std::array::from_fn(|j| DualQuat::from_rigid(&(posed.parts[j] * bind.parts[j].inverse())))
}

/// A vertex's blended motion: the weighted sum of its joints' dual quaternions, each turned into
/// the first one's hemisphere (q and −q are the same rotation), normalised.
pub fn blend(motions: &[DualQuat; JOINT_COUNT], joints: [u16; 4], weights: [f32; 4]) -> DualQuat {
    let pivot = Vec4::from(motions[joints[0] as usize].real);
    let (mut real, mut dual) = (Vec4::ZERO, Vec4::ZERO);
    for k in 0..4 {
        let m = motions[joints[k] as usize];
        let (r, d) = (Vec4::from(m.real), Vec4::from(m.dual));
        let w = if r.dot(pivot) < 0.0 {
            -weights[k]
        } else {
            weights[k]
        };
        real += r * w;
        dual += d * w;
    }
    let norm = real.length();
    DualQuat {
        real: Quat::from_vec4(real / norm),
        dual: Quat::from_vec4(dual / norm),
    }
}

/// Positions and normals of `mesh` deformed by the joints' motions.
pub fn deform(mesh: &SkinnedMesh, motions: &[DualQuat; JOINT_COUNT]) -> (Vec<Vec3>, Vec<Vec3>) {
    (0..mesh.vertex_count())
        .map(|v| {
            let m = blend(motions, mesh.joints[v], mesh.weights[v]);
            (
                m.transform_point(Vec3::from(mesh.positions[v])),
                m.real * Vec3::from(mesh.normals[v]),
            )
        })
        .unzip()
}

/// The box holding the deformed mesh (lowest corner, highest corner), as drawn.
pub fn bounds(mesh: &SkinnedMesh, motions: &[DualQuat; JOINT_COUNT]) -> [Vec3; 2] {
    (0..mesh.vertex_count())
        .map(|v| {
            let m = blend(motions, mesh.joints[v], mesh.weights[v]);
            m.transform_point(Vec3::from(mesh.positions[v]))
        })
        .fold([Vec3::MAX, Vec3::MIN], |[lo, hi], p| [lo.min(p), hi.max(p)])
}

/// Lifts (or lowers) a posed body so the mesh deformed by it rests on y = 0, as
/// `Ground::Contact` does for the mannequin's shapes; returns the joints' motions for the
/// grounded pose and the grounded surface's [`bounds`]. `posed.min_y` becomes the drawn
/// surface's lowest point, 0.
pub fn ground(
    mesh: &SkinnedMesh,
    bind: &PosedBody,
    posed: &mut PosedBody,
) -> ([DualQuat; JOINT_COUNT], [Vec3; 2]) {
    let [lo, hi] = bounds(mesh, &joint_motions(bind, posed));
    // Every joint moved by the same lift moves the blended surface by it too: one pass over
    // the vertices is enough.
    let lift_by = Vec3::new(0.0, -lo.y, 0.0);
    lift(posed, lift_by.y);
    posed.min_y = 0.0;
    (joint_motions(bind, posed), [lo + lift_by, hi + lift_by])
}

fn lift(posed: &mut PosedBody, dy: f32) {
    for frame in &mut posed.parts {
        frame.translation.y += dy;
    }
    posed.base_y += dy;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::bind_pose;
    use crate::surface::skin_mesh;
    use body::{Axis, Body, BodySize, Part, Pose};

    /// The area of the skin's section by the plane through `centre` with normal `normal`,
    /// counting only triangles bound mostly to `parts` and within `reach` of the centre (so the
    /// plane's other cuts through the body do not count). Each cut segment is oriented by its
    /// triangle's winding, so the loop's signed area is the section's.
    fn section(
        mesh: &SkinnedMesh,
        positions: &[Vec3],
        parts: &[Part],
        centre: Vec3,
        normal: Vec3,
        reach: f32,
    ) -> f32 {
        let mut area = 0.0;
        for triangle in mesh.indices.chunks_exact(3) {
            let ids = [0, 1, 2].map(|k| triangle[k] as usize);
            if !ids.iter().all(|&v| {
                parts
                    .iter()
                    .any(|p| p.index() == mesh.joints[v][0] as usize)
            }) {
                continue;
            }
            let p = ids.map(|v| positions[v]);
            let side = p.map(|q| (q - centre).dot(normal));
            let mut cut = Vec::new();
            for k in 0..3 {
                let (a, b) = (k, (k + 1) % 3);
                if (side[a] < 0.0) != (side[b] < 0.0) {
                    let t = side[a] / (side[a] - side[b]);
                    cut.push(p[a].lerp(p[b], t));
                }
            }
            let [a, b] = match cut.as_slice() {
                [a, b] => [*a, *b],
                _ => continue,
            };
            if (a - centre).length() > reach || (b - centre).length() > reach {
                continue;
            }
            let face = (p[1] - p[0]).cross(p[2] - p[0]);
            // Around the outside of the section, counter-clockwise about the plane's normal.
            let along = normal.cross(face);
            let (a, b) = if (b - a).dot(along) < 0.0 {
                (a, b)
            } else {
                (b, a)
            };
            area += 0.5 * (a - centre).cross(b - centre).dot(normal);
        }
        area.abs()
    }

    struct Case {
        body: Body,
        mesh: SkinnedMesh,
    }

    impl Case {
        fn new() -> Case {
            let body = Body::new(BodySize::default());
            let mesh = skin_mesh(&body);
            Case { body, mesh }
        }

        fn posed(&self, part: Part, axis: Axis, degrees: f32) -> (body::PosedBody, Vec<Vec3>) {
            let mut pose = Pose::default();
            pose.set_angle(part, axis, degrees);
            let posed = self.body.pose(&pose);
            let (positions, _) = deform(&self.mesh, &joint_motions(&bind_pose(&self.body), &posed));
            (posed, positions)
        }

        /// The section at `part`'s joint, bent by `degrees` about `axis`, over the rest's: the
        /// plane halves the angle between the two segments.
        fn kept(&self, part: Part, axis: Axis, degrees: f32, offset: f32) -> f32 {
            let parent = part.parent().expect("a joint");
            let parts = [parent, part];
            let reach = 4.0 * crate::solid::joint_size(self.body.size(), part) + offset.abs();
            let measure = |posed: &body::PosedBody, positions: &[Vec3]| {
                let joint = posed.joint_position(part);
                let up = (posed.joint_position(parent) - joint).normalize();
                let down = -Vec3::from(posed.parts[part.index()].matrix3.y_axis);
                let normal = (down - up).normalize();
                section(
                    &self.mesh,
                    positions,
                    &parts,
                    joint + normal * offset,
                    normal,
                    reach,
                )
            };
            let (rest, at_rest) = self.posed(part, axis, 0.0);
            let (bent, positions) = self.posed(part, axis, degrees);
            measure(&bent, &positions) / measure(&rest, &at_rest)
        }
    }

    #[test]
    fn elbows_and_knees_bent_140_degrees_keep_most_of_their_section() {
        let case = Case::new();
        for (part, degrees) in [
            (Part::LLowerArm, -140.0),
            (Part::RLowerArm, -140.0),
            (Part::LLowerLeg, 140.0),
            (Part::RLowerLeg, 140.0),
        ] {
            let kept = case.kept(part, Axis::X, degrees, 0.0);
            assert!(
                kept >= 0.6,
                "{part:?} at {degrees}°: {:.0} % of the section",
                kept * 100.0
            );
        }
    }

    #[test]
    fn a_forearm_twisted_90_degrees_keeps_its_section_along_the_twist() {
        let case = Case::new();
        let size = crate::solid::joint_size(case.body.size(), Part::LLowerArm);
        for offset in [-size, -0.5 * size, 0.0, 0.5 * size, size] {
            let kept = case.kept(Part::LLowerArm, Axis::Y, 90.0, offset);
            assert!(kept >= 0.9, "{offset}: {:.0} %", kept * 100.0);
        }
    }

    #[test]
    fn the_section_measure_sees_a_collapse() {
        // Linear blending of the same weights (a matrix sum) at a half turn: the blend region
        // pinches, which the measure must report; dual quaternions keep it.
        let case = Case::new();
        let mut pose = Pose::default();
        pose.set_angle(Part::LLowerArm, Axis::Y, 180.0);
        let posed = case.body.pose(&pose);
        let bind = bind_pose(&case.body);
        let matrices: Vec<Affine3A> = (0..JOINT_COUNT)
            .map(|j| posed.parts[j] * bind.parts[j].inverse())
            .collect();
        let linear: Vec<Vec3> = (0..case.mesh.vertex_count())
            .map(|v| {
                let p = Vec3::from(case.mesh.positions[v]);
                (0..4)
                    .map(|k| {
                        let j = case.mesh.joints[v][k] as usize;
                        matrices[j].transform_point3(p) * case.mesh.weights[v][k]
                    })
                    .sum()
            })
            .collect();
        let (dual, _) = deform(&case.mesh, &joint_motions(&bind, &posed));
        let elbow = posed.joint_position(Part::LLowerArm);
        let normal = Vec3::Y;
        let parts = [Part::LUpperArm, Part::LLowerArm];
        let reach = 0.3;
        let (_, rest) = case.posed(Part::LLowerArm, Axis::Y, 0.0);
        let at_rest = section(&case.mesh, &rest, &parts, elbow, normal, reach);
        let lbs = section(&case.mesh, &linear, &parts, elbow, normal, reach) / at_rest;
        let dqs = section(&case.mesh, &dual, &parts, elbow, normal, reach) / at_rest;
        assert!(lbs < 0.6, "linear blending keeps {lbs}");
        assert!(dqs > 0.9, "dual quaternions keep {dqs}");
    }

    #[test]
    fn joint_motions_are_the_identity_in_the_bind_pose_and_rigid_parts_follow_their_frame() {
        let case = Case::new();
        let bind = bind_pose(&case.body);
        for m in joint_motions(&bind, &bind) {
            assert!(
                m.real.abs_diff_eq(Quat::IDENTITY, 1e-6)
                    || m.real.abs_diff_eq(-Quat::IDENTITY, 1e-6)
            );
            assert!(m.translation().length() < 1e-5);
        }
        let (posed, positions) = case.posed(Part::LUpperLeg, Axis::X, -50.0);
        let motion =
            posed.parts[Part::LLowerLeg.index()] * bind.parts[Part::LLowerLeg.index()].inverse();
        let rigid = (0..case.mesh.vertex_count())
            .find(|&v| {
                case.mesh.joints[v][0] as usize == Part::LLowerLeg.index()
                    && case.mesh.weights[v][0] == 1.0
            })
            .expect("a shin vertex bound to the shin alone");
        let expected = motion.transform_point3(Vec3::from(case.mesh.positions[rigid]));
        assert!((positions[rigid] - expected).length() < 1e-4);
    }

    #[test]
    fn grounding_puts_the_deformed_skin_on_the_floor() {
        let case = Case::new();
        let bind = bind_pose(&case.body);
        let clip = animation::Clip::seed_walk();
        for frame in [0, 37, 90] {
            let mut posed = case.body.pose(&clip.sample_frame(frame, 20));
            let (motions, _) = ground(&case.mesh, &bind, &mut posed);
            let (positions, _) = deform(&case.mesh, &motions);
            let lowest = positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
            assert!(
                lowest.abs() < 1e-5 && posed.min_y.abs() < 1e-5,
                "frame {frame}: {lowest}"
            );
        }
    }
}
