//! The program's wiring from a posed body to the renderer's primitives: a colour per part,
//! a floor and a camera sized to the body. Shared by `mannequin render` and the viewer.

use std::sync::Arc;

use body::{Axis, Body, Ground, Joint, Part, Pose, PosedBody, Range, Side};
use glam::{Mat4, Quat, Vec3};
use render::{Floor, Primitive, Scene, Shape, SkinnedDraw, StereoCamera};

/// The seed's default body stands about this tall (model units); the renderer's default
/// camera and floor are laid out for it and scale with other bodies.
const SEED_STATURE: f32 = 2.6;

/// Linear RGB of a part's boxes. Every colour is clearly saturated, so the body stands apart
/// from the grey floor and background (the render tests find it by its colour), and the two
/// sides differ so a turn or a stride reads at a glance.
fn part_color(part: Part) -> [f32; 3] {
    match (part, part.side()) {
        (Part::Head, _) => [0.75, 0.42, 0.28],
        (Part::Torso | Part::Chest, _) => [0.10, 0.22, 0.60],
        (Part::Base, _) => [0.08, 0.14, 0.40],
        (_, Side::Left) => [0.12, 0.50, 0.22],
        (_, _) => [0.62, 0.28, 0.06],
    }
}

/// The colour of a primitive: joints (spheres) a little lighter than their part.
pub fn primitive_color(part: Part, shape: Shape) -> [f32; 4] {
    let [r, g, b] = part_color(part);
    let lift = |c: f32| match shape {
        Shape::Box => c,
        Shape::Sphere => c + (1.0 - c) * 0.25,
    };
    [lift(r), lift(g), lift(b), 1.0]
}

fn shape(shape: body::Shape) -> Shape {
    match shape {
        body::Shape::Box => Shape::Box,
        body::Shape::Sphere => Shape::Sphere,
    }
}

/// Parts outside their range of motion (see [`tinted_body_scene`]): a magenta no part has.
const VIOLATION_COLOR: [f32; 4] = [0.85, 0.02, 0.70, 1.0];
/// The range drawn for the joint limits dialog: beads along the arc, spokes at its ends.
const RANGE_COLOR: [f32; 4] = [1.0, 0.85, 0.0, 1.0];
const RANGE_END_COLOR: [f32; 4] = [1.0, 0.5, 0.0, 1.0];
/// Beads along a range's arc: one every few degrees, at least two.
const DEGREES_PER_BEAD: f32 = 6.0;

/// The scene of one posed body standing on a floor sized to its stature, centred on `centre`
/// (x and z; the view follows a body that travels).
pub fn body_scene(body: &Body, posed: &PosedBody, centre: Vec3) -> Scene {
    tinted_body_scene(body, posed, centre, &[])
}

/// As [`body_scene`], with the parts in `tinted` drawn in the violation colour.
pub fn tinted_body_scene(body: &Body, posed: &PosedBody, centre: Vec3, tinted: &[Part]) -> Scene {
    painted_body_scene(body, posed, centre, |part, shape| {
        if tinted.contains(&part) {
            VIOLATION_COLOR
        } else {
            primitive_color(part, shape)
        }
    })
}

/// As [`body_scene`], each primitive in the colour `paint` gives its part (linear RGBA).
pub fn painted_body_scene(
    body: &Body,
    posed: &PosedBody,
    centre: Vec3,
    paint: impl Fn(Part, Shape) -> [f32; 4],
) -> Scene {
    Scene {
        primitives: body_primitives(body, posed, paint).collect(),
        floor: Some(body_floor(body, centre)),
        ..Scene::default()
    }
}

/// The floor sized to the body's stature, centred under `centre`.
fn body_floor(body: &Body, centre: Vec3) -> Floor {
    let scale = body.standing_height() / SEED_STATURE;
    let floor = Floor::default();
    Floor {
        half_extent: floor.half_extent * scale,
        checker: floor.checker * scale,
        centre: [centre.x, centre.z],
        ..floor
    }
}

/// The skin of one body before it is uploaded: its mesh in the bind pose, and its vertices a
/// little inside for a ghost of the same body (made on any thread; the viewer makes it on one
/// of its own).
pub struct BodySkin {
    /// The measures the skin was made for.
    size: body::BodySize,
    mesh: skin::SkinnedMesh,
    bind: PosedBody,
    inset: Vec<[f32; 3]>,
}

/// How far (in statures) the ghost's skin lies inside the person's: where both bodies
/// coincide the person shows, and the ghost appears only where the two part.
const GHOST_INSET_STATURES: f32 = 0.004;

impl BodySkin {
    pub fn new(body: &Body) -> BodySkin {
        let mesh = skin::skin_mesh(body);
        let depth = GHOST_INSET_STATURES * body.standing_height();
        let inset = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .map(|(p, n)| (Vec3::from(*p) - depth * Vec3::from(*n)).to_array())
            .collect();
        BodySkin {
            size: body.size().clone(),
            bind: skin::bind_pose(body),
            mesh,
            inset,
        }
    }
}

/// The skin look's surface of one body: its mesh on the CPU (to ground and bound it, by the
/// same formula the shader uses) and uploaded for the renderer, with the ghost's copy.
pub struct SkinSurface {
    skin: BodySkin,
    gpu: Arc<render::SkinnedMesh>,
    inset: Arc<render::SkinnedMesh>,
}

impl SkinSurface {
    pub fn new(ctx: &render::Context, body: &Body) -> anyhow::Result<SkinSurface> {
        SkinSurface::upload(ctx, BodySkin::new(body))
    }

    /// Uploads a made skin: copies into host-visible buffers, small beside making it.
    pub fn upload(ctx: &render::Context, skin: BodySkin) -> anyhow::Result<SkinSurface> {
        Ok(SkinSurface {
            gpu: upload(ctx, &skin.mesh, &skin.mesh.positions)?,
            inset: upload(ctx, &skin.mesh, &skin.inset)?,
            skin,
        })
    }

    /// Whether the skin was made for a body of these measures.
    pub fn fits(&self, body: &Body) -> bool {
        self.skin.size == *body.size()
    }

    /// The skin deformed by `posed`, each part's skin in the colour `paint` gives it. With
    /// `Ground::Contact`, `posed` is first lifted so the deformed skin's lowest point is on
    /// y = 0 (the mannequin's primitives ground it otherwise).
    pub fn draw(
        &self,
        posed: &mut PosedBody,
        ground: Ground,
        paint: impl Fn(Part) -> [f32; 4],
    ) -> SkinnedDraw {
        self.draw_mesh(&self.gpu, posed, ground, paint)
    }

    /// A ghost of the same body in `posed`, all in `color`, just inside where the skin would be.
    pub fn draw_ghost(
        &self,
        posed: &mut PosedBody,
        ground: Ground,
        color: [f32; 4],
    ) -> SkinnedDraw {
        self.draw_mesh(&self.inset, posed, ground, |_| color)
    }

    fn draw_mesh(
        &self,
        gpu: &Arc<render::SkinnedMesh>,
        posed: &mut PosedBody,
        ground: Ground,
        paint: impl Fn(Part) -> [f32; 4],
    ) -> SkinnedDraw {
        let (motions, bounds) = match ground {
            Ground::Contact => skin::ground(&self.skin.mesh, &self.skin.bind, posed),
            Ground::Capture => {
                let motions = skin::joint_motions(&self.skin.bind, posed);
                (motions, skin::bounds(&self.skin.mesh, &motions))
            }
        };
        SkinnedDraw {
            mesh: gpu.clone(),
            motions: motions.iter().map(|m| m.to_array()).collect(),
            colors: Part::ALL.map(&paint).to_vec(),
            bounds,
        }
    }
}

/// `mesh` uploaded with its vertices at `positions`.
fn upload(
    ctx: &render::Context,
    mesh: &skin::SkinnedMesh,
    positions: &[[f32; 3]],
) -> anyhow::Result<Arc<render::SkinnedMesh>> {
    Ok(render::SkinnedMesh::new(
        ctx,
        &render::SkinnedMeshData {
            positions,
            normals: &mesh.normals,
            joints: &mesh.joints,
            weights: &mesh.weights,
            indices: &mesh.indices,
        },
    )?)
}

/// The skin look's scene: `surface` deformed by `posed` (grounded as `ground` says) on the
/// body's floor.
pub fn skin_scene(
    body: &Body,
    surface: &SkinSurface,
    posed: &mut PosedBody,
    ground: Ground,
    centre: Vec3,
    paint: impl Fn(Part) -> [f32; 4],
) -> Scene {
    Scene {
        skinned: vec![surface.draw(posed, ground, paint)],
        floor: Some(body_floor(body, centre)),
        ..Scene::default()
    }
}

/// The skin's colour (linear RGBA), and the violation colour for `tinted` parts.
pub fn skin_color(part: Part, tinted: &[Part]) -> [f32; 4] {
    if tinted.contains(&part) {
        VIOLATION_COLOR
    } else {
        crate::look::Look::Skin.colour()
    }
}

/// The body's boxes and spheres where `posed` places them, each in the colour `paint` gives.
pub fn body_primitives<'a>(
    body: &'a Body,
    posed: &'a PosedBody,
    paint: impl Fn(Part, Shape) -> [f32; 4] + 'a,
) -> impl Iterator<Item = Primitive> + 'a {
    body.place_primitives(posed).map(move |p| {
        let shape = shape(p.shape);
        Primitive {
            shape,
            transform: p.transform.into(),
            color: paint(p.part, shape),
        }
    })
}

/// The range of `joint` about `axis` drawn where the body stands in `pose`: the path its part
/// sweeps from `range.min` to `range.max` (the other angles held), as beads just beyond the
/// part's far end, and a spoke from the joint to each end. Geometry of our own making: the
/// renderer only sees spheres and boxes.
pub fn range_arc(
    body: &Body,
    pose: &Pose,
    posed: &PosedBody,
    joint: Joint,
    axis: Axis,
    range: Range,
) -> Vec<Primitive> {
    let part = joint.child();
    let Some(parent) = part.parent() else {
        return Vec::new();
    };
    // Just beyond the far end of the part's box (its centre lies halfway along it).
    let Some(reach) = body
        .part_primitives()
        .iter()
        .find(|p| p.part == part && p.shape == body::Shape::Box)
        .map(|p| Vec3::from(p.centre) * 2.0)
    else {
        return Vec::new();
    };
    let stature = body.standing_height();
    let bead = 0.012 * stature;
    let pivot = posed.joint_position(part);
    // The point the part reaches at `degrees`, in the body as it stands now: the swept pose is
    // grounded anew, so it is moved back to where the parent is.
    let reach_at = |degrees: f32| {
        let mut swept = *pose;
        swept.set_angle(part, axis, degrees);
        let swept = body.pose(&swept);
        let back = posed.joint_position(parent) - swept.joint_position(parent);
        swept.parts[part.index()].transform_point3(reach) + back
    };
    let span = range.max - range.min;
    let beads = ((span / DEGREES_PER_BEAD).ceil() as usize).max(1) + 1;
    let mut primitives: Vec<Primitive> = (0..beads)
        .map(|i| {
            let degrees = range.min + span * i as f32 / (beads - 1) as f32;
            Primitive {
                shape: Shape::Sphere,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::splat(bead),
                    Quat::IDENTITY,
                    reach_at(degrees),
                ),
                color: RANGE_COLOR,
            }
        })
        .collect();
    for end in [range.min, range.max] {
        primitives.push(spoke(pivot, reach_at(end), bead * 0.6));
    }
    primitives
}

/// A thin box from `from` to `to`.
fn spoke(from: Vec3, to: Vec3, half_width: f32) -> Primitive {
    let along = to - from;
    let rotation = Quat::from_rotation_arc(Vec3::Y, along.normalize_or(Vec3::Y));
    Primitive {
        shape: Shape::Box,
        transform: Mat4::from_scale_rotation_translation(
            Vec3::new(half_width, along.length() / 2.0, half_width),
            rotation,
            (from + to) / 2.0,
        ),
        color: RANGE_END_COLOR,
    }
}

/// The default camera for a body of `stature`: the renderer's default (laid out for the seed's
/// body) scaled, so any body fills the frame the same way with the same comfortable stereo;
/// centred on `centre` (x and z).
pub fn default_camera(stature: f32, centre: Vec3) -> StereoCamera {
    let scale = stature / SEED_STATURE;
    let camera = StereoCamera::default();
    StereoCamera {
        centre,
        camera_distance: camera.camera_distance * scale,
        height: camera.height * scale,
        zero_parallax_z: camera.zero_parallax_z * scale,
        eye_separation: camera.eye_separation * scale,
        near: camera.near * scale,
        far: camera.far * scale,
        ..camera
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use body::Profile;
    use render::Screen;

    fn saturation(c: [f32; 4]) -> f32 {
        let max = c[0].max(c[1]).max(c[2]);
        let min = c[0].min(c[1]).min(c[2]);
        max - min
    }

    #[test]
    fn docs_stereo_gives_the_programs_figures_for_the_default_body() {
        let doc = include_str!("../../../docs/stereo.md");
        let stature = Body::new(Profile::default().size).standing_height();
        let camera = default_camera(stature, glam::Vec3::ZERO);
        let row = |field: &str| {
            doc.lines()
                .find(|line| line.contains(&format!("`{field}`")))
                .unwrap_or_else(|| panic!("docs/stereo.md has a row for {field}"))
        };
        let last_column = |field: &str| {
            row(field)
                .trim_end_matches('|')
                .rsplit('|')
                .next()
                .map(str::trim)
                .unwrap_or_default()
                .to_string()
        };
        assert!(
            doc.contains(&format!("{stature:.3} units tall")),
            "stature {stature:.3}"
        );
        for (field, value) in [
            ("camera_distance", camera.camera_distance),
            ("height", camera.height),
            ("eye_separation", camera.eye_separation),
            ("zero_parallax_z", camera.zero_parallax_z),
        ] {
            let written: f32 = last_column(field).parse().unwrap_or(f32::NAN);
            assert!(
                (written - value).abs() < 5e-4,
                "{field}: the page says {written}, the program {value}"
            );
        }
    }

    #[test]
    fn every_part_is_coloured_and_the_sides_differ() {
        for part in Part::ALL {
            for s in [Shape::Box, Shape::Sphere] {
                assert!(saturation(primitive_color(part, s)) > 0.2, "{part:?} {s:?}");
            }
        }
        assert_ne!(
            primitive_color(Part::LUpperArm, Shape::Box),
            primitive_color(Part::RUpperArm, Shape::Box)
        );
    }

    #[test]
    fn the_scene_holds_every_primitive_on_a_floor() {
        let body = Body::new(Profile::default().size);
        let posed = body.pose(&animation::Clip::seed_walk().sample(0.5));
        let scene = body_scene(&body, &posed, Vec3::ZERO);
        assert_eq!(scene.primitives.len(), body.part_primitives().len());
        assert!(scene.floor.is_some());
    }

    #[test]
    fn the_default_view_of_the_walk_is_comfortable() {
        let body = Body::new(Profile::default().size);
        let stature = body.standing_height();
        let clip = animation::Clip::seed_walk();
        for frame in (0..160).step_by(10) {
            let scene = body_scene(&body, &body.pose(&clip.sample_frame(frame, 20)), Vec3::ZERO);
            for turn_deg in [0.0, 90.0, 200.0] {
                let camera = StereoCamera {
                    turn_deg,
                    ..default_camera(stature, Vec3::ZERO)
                };
                let depth = scene.depth_range(&camera).unwrap();
                let report = camera.check_parallax(depth, 16.0 / 9.0, &Screen::default());
                assert!(
                    report.comfortable(),
                    "frame {frame}, turn {turn_deg}: {report:?}"
                );
            }
        }
    }

    #[test]
    fn tinted_parts_take_the_violation_colour_and_only_they() {
        let body = Body::new(Profile::default().size);
        let posed = body.pose(&Pose::default());
        let scene = tinted_body_scene(&body, &posed, Vec3::ZERO, &[Part::LLowerLeg]);
        let tinted: Vec<Part> = body
            .place_primitives(&posed)
            .zip(&scene.primitives)
            .filter(|(_, drawn)| drawn.color == VIOLATION_COLOR)
            .map(|(placed, _)| placed.part)
            .collect();
        assert_eq!(
            tinted,
            [Part::LLowerLeg, Part::LLowerLeg],
            "its sphere and box"
        );
    }

    #[test]
    fn a_range_arc_runs_from_one_bound_to_the_other_around_the_joint() {
        let body = Body::new(Profile::default().size);
        let pose = Pose::default();
        let posed = body.pose(&pose);
        let knee = Range::new(0.0, 135.0);
        let arc = range_arc(&body, &pose, &posed, Joint::LKnee, Axis::X, knee);
        let beads: Vec<Vec3> = arc
            .iter()
            .filter(|p| p.shape == Shape::Sphere)
            .map(|p| p.transform.w_axis.truncate())
            .collect();
        assert_eq!(beads.len(), 24, "135° at 6° a bead, both ends");
        assert_eq!(arc.len(), beads.len() + 2, "and a spoke to each end");
        let pivot = posed.joint_position(Part::LLowerLeg);
        let radius = (beads[0] - pivot).length();
        for bead in &beads {
            // A circle about the knee in the leg's plane (x constant).
            assert!(((*bead - pivot).length() - radius).abs() < 1e-3 * radius);
            assert!((bead.x - pivot.x).abs() < 1e-4);
        }
        // At 0° the shank hangs straight down; flexion (+x) swings it backward (−z).
        assert!(beads[0].y < pivot.y && (beads[0].z - pivot.z).abs() < 1e-4);
        assert!(beads[12].z < pivot.z, "{:?}", beads[12]);
        // The arc is drawn where the body is: the foot sweep does not re-ground it.
        let other = range_arc(
            &body,
            &pose,
            &posed,
            Joint::LHip,
            Axis::X,
            Range::new(-120.0, 30.0),
        );
        let hip = posed.joint_position(Part::LUpperLeg);
        let first = other[0].transform.w_axis.truncate();
        assert!(
            first.y > hip.y,
            "hip flexion of 120° lifts the leg above the hip: {first:?}"
        );
    }

    #[test]
    fn the_camera_scales_with_the_body() {
        let small = default_camera(1.3, Vec3::ZERO);
        let seed = default_camera(SEED_STATURE, Vec3::ZERO);
        assert!((small.camera_distance * 2.0 - seed.camera_distance).abs() < 1e-5);
        assert!((small.eye_separation * 2.0 - seed.eye_separation).abs() < 1e-6);
        assert_eq!(small.vertical_fov_deg, seed.vertical_fov_deg);
    }
}
