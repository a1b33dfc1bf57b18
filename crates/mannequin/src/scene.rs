//! The program's wiring from a posed body to the renderer's primitives: a colour per part,
//! a floor and a camera sized to the body. Shared by `mannequin render` and the viewer.

use body::{Body, Part, PosedBody, Side};
use glam::Vec3;
use render::{Floor, Primitive, Scene, Shape, StereoCamera};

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

/// The scene of one posed body standing on a floor sized to its stature, centred on `centre`
/// (x and z; the view follows a body that travels).
pub fn body_scene(body: &Body, posed: &PosedBody, centre: Vec3) -> Scene {
    let stature = body.standing_height();
    let scale = stature / SEED_STATURE;
    let floor = Floor::default();
    Scene {
        primitives: body
            .place_primitives(posed)
            .map(|p| {
                let shape = shape(p.shape);
                Primitive {
                    shape,
                    transform: p.transform.into(),
                    color: primitive_color(p.part, shape),
                }
            })
            .collect(),
        floor: Some(Floor {
            half_extent: floor.half_extent * scale,
            checker: floor.checker * scale,
            centre: [centre.x, centre.z],
            ..floor
        }),
        ..Scene::default()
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
    use body::{Body, Profile};
    use render::Screen;

    fn saturation(c: [f32; 4]) -> f32 {
        let max = c[0].max(c[1]).max(c[2]);
        let min = c[0].min(c[1]).min(c[2]);
        max - min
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
    fn the_camera_scales_with_the_body() {
        let small = default_camera(1.3, Vec3::ZERO);
        let seed = default_camera(SEED_STATURE, Vec3::ZERO);
        assert!((small.camera_distance * 2.0 - seed.camera_distance).abs() < 1e-5);
        assert!((small.eye_separation * 2.0 - seed.eye_separation).abs() < 1e-6);
        assert_eq!(small.vertical_fov_deg, seed.vertical_fov_deg);
    }
}
