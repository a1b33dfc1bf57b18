//! Renders on the real device (lavapipe in CI) with the validation layer on; every test ends
//! by asserting its context saw no validation error.

use glam::{Mat4, Vec3};
use render::*;

fn context() -> Context {
    let ctx = Context::new(&ContextOptions {
        validation: true,
        ..ContextOptions::default()
    })
    .expect("a Vulkan device (lavapipe: install mesa-vulkan-drivers)");
    assert!(ctx.validation_enabled());
    ctx
}

fn assert_no_validation_errors(ctx: &Context) {
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (see the log)"
    );
}

fn render(
    ctx: &Context,
    output: Output,
    size: (u32, u32),
    multiview: bool,
    scene: &Scene,
    camera: &StereoCamera,
) -> Vec<RgbaImage> {
    let mut renderer = OffscreenRenderer::new(
        ctx,
        &OffscreenOptions {
            width: size.0,
            height: size.1,
            output,
            multiview,
        },
    )
    .expect("an offscreen renderer");
    renderer.render(scene, camera).expect("a render").to_vec()
}

fn solid(shape: Shape, at: Vec3, scale: Vec3, color: [f32; 4]) -> Primitive {
    Primitive {
        shape,
        transform: Mat4::from_translation(at) * Mat4::from_scale(scale),
        color,
    }
}

const RED: [f32; 4] = [0.8, 0.05, 0.05, 1.0];
const BLUE: [f32; 4] = [0.05, 0.1, 0.8, 1.0];

fn test_scene() -> Scene {
    Scene {
        primitives: vec![
            Primitive {
                shape: Shape::Box,
                transform: Mat4::from_translation(Vec3::new(-0.6, 1.0, 0.3))
                    * Mat4::from_rotation_y(0.5)
                    * Mat4::from_scale(Vec3::new(0.3, 0.6, 0.3)),
                color: RED,
            },
            solid(
                Shape::Sphere,
                Vec3::new(0.6, 1.2, -0.4),
                Vec3::splat(0.4),
                BLUE,
            ),
        ],
        ..Scene::default()
    }
}

/// Largest difference of any channel between two images.
fn max_difference(a: &RgbaImage, b: &RgbaImage) -> u8 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.pixels
        .iter()
        .zip(&b.pixels)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

#[test]
fn multiview_and_two_passes_draw_the_same_pair() {
    let ctx = context();
    assert!(ctx.device_info().multiview, "lavapipe has multiview");
    let camera = StereoCamera::default();
    let one_pass = render(&ctx, Output::Pair, (240, 180), true, &test_scene(), &camera);
    let two_passes = render(
        &ctx,
        Output::Pair,
        (240, 180),
        false,
        &test_scene(),
        &camera,
    );
    assert_eq!(one_pass.len(), 2);
    for (a, b) in one_pass.iter().zip(&two_passes) {
        assert!(max_difference(a, b) <= 1, "multiview and two passes differ");
    }
    assert!(
        max_difference(&one_pass[0], &one_pass[1]) > 10,
        "the eyes see different images"
    );
    assert_no_validation_errors(&ctx);
}

#[test]
fn renders_are_deterministic() {
    let ctx = context();
    let camera = StereoCamera::default();
    let first = render(
        &ctx,
        Output::Anaglyph,
        (200, 150),
        true,
        &test_scene(),
        &camera,
    );
    let second = render(
        &ctx,
        Output::Anaglyph,
        (200, 150),
        true,
        &test_scene(),
        &camera,
    );
    assert_eq!(first, second);
    assert_no_validation_errors(&ctx);
}

#[test]
fn solid_parts_hide_what_is_behind_them() {
    // The seed's figure was see-through. A near red box in front of a far blue one: the
    // middle shows red whichever is listed first.
    let ctx = context();
    let near = solid(Shape::Box, Vec3::new(0.0, 1.3, 1.0), Vec3::splat(0.3), RED);
    let far = solid(
        Shape::Box,
        Vec3::new(0.0, 1.3, -1.0),
        Vec3::splat(0.6),
        BLUE,
    );
    for primitives in [vec![near, far], vec![far, near]] {
        let scene = Scene {
            primitives,
            floor: None,
            ..Scene::default()
        };
        let image = &render(
            &ctx,
            Output::Mono,
            (120, 90),
            true,
            &scene,
            &StereoCamera::default(),
        )[0];
        let [r, _, b, _] = image.pixel(60, 45);
        assert!(
            r > 100 && b < 60,
            "centre is red: {:?}",
            image.pixel(60, 45)
        );
        // Beside the small near box, the big far box shows.
        let [r, _, b, _] = image.pixel(60 + 14, 45);
        assert!(
            b > 100 && r < 60,
            "beside it, blue: {:?}",
            image.pixel(74, 45)
        );
    }
    assert_no_validation_errors(&ctx);
}

#[test]
fn back_faces_are_culled_and_mirrored_parts_still_show_their_outside() {
    // A white cube facing the camera: its front face is lit by the key light, its inside
    // (what a wrong cull would show) only by the ambient light. Mirroring the cube in x gives
    // the same cube, so the image must not change.
    let ctx = context();
    let white = [0.8, 0.8, 0.8, 1.0];
    let at = Vec3::new(0.0, 1.3, 0.0);
    let plain = Mat4::from_translation(at) * Mat4::from_scale(Vec3::splat(0.5));
    let mirrored = plain * Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    let image_of = |transform| {
        let scene = Scene {
            primitives: vec![Primitive {
                shape: Shape::Box,
                transform,
                color: white,
            }],
            floor: None,
            ..Scene::default()
        };
        render(
            &ctx,
            Output::Mono,
            (96, 72),
            true,
            &scene,
            &StereoCamera::default(),
        )
        .remove(0)
    };
    let (plain, mirrored) = (image_of(plain), image_of(mirrored));
    let [r, g, b, _] = plain.pixel(48, 36);
    assert!(
        r > 160 && g > 160 && b > 160,
        "the lit front face shows: {:?}",
        [r, g, b]
    );
    assert!(
        max_difference(&plain, &mirrored) <= 1,
        "a mirrored cube looks the same"
    );
    assert_no_validation_errors(&ctx);
}

/// Centroid (x, y) in pixels of the pixels whose red channel is high and blue low.
fn red_centroid(image: &RgbaImage) -> (f64, f64, usize) {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
    for y in 0..image.height {
        for x in 0..image.width {
            let [r, g, b, _] = image.pixel(x, y);
            if r > 80 && g < 60 && b < 60 {
                sx += f64::from(x) + 0.5;
                sy += f64::from(y) + 0.5;
                n += 1;
            }
        }
    }
    assert!(n > 50, "marker visible ({n} pixels)");
    (sx / n as f64, sy / n as f64, n)
}

#[test]
fn marker_disparity_matches_the_projection_formula() {
    let ctx = context();
    let (width, height) = (320u32, 240u32);
    let cameras = [
        StereoCamera::default(),
        StereoCamera {
            magnitude: 1.6,
            balance: 1.2,
            zero_parallax_z: 0.5,
            ..StereoCamera::default()
        },
    ];
    for camera in cameras {
        for z in [-3.0f32, -1.0, 0.0, 1.5] {
            // A flat disc facing the camera: every point at the same depth, so its pixels'
            // centroid is the projection of its centre (a square would quantise to half pixels:
            // its straight edges cover whole pixel rows and columns).
            let centre = Vec3::new(0.3, 1.1, z);
            let scene = Scene {
                primitives: vec![solid(
                    Shape::Sphere,
                    centre,
                    Vec3::new(0.25, 0.25, 0.001),
                    RED,
                )],
                floor: None,
                ..Scene::default()
            };
            let pair = render(&ctx, Output::Pair, (width, height), true, &scene, &camera);
            let (left, right) = (red_centroid(&pair[0]), red_centroid(&pair[1]));
            let measured = right.0 - left.0;
            let expected = f64::from(camera.parallax_pixels(z, width, height));
            assert!(
                (measured - expected).abs() < 0.5,
                "z {z}: disparity {measured:.3} px, formula {expected:.3} px ({camera:?})"
            );
            assert!((right.1 - left.1).abs() < 0.25, "no vertical parallax");
            // And the left image sits where the seed's formula puts it.
            let ndc = camera.project(View::Eye(Eye::Left), centre, width as f32 / height as f32);
            let x = f64::from((ndc.x + 1.0) * 0.5 * width as f32);
            let y = f64::from((1.0 - ndc.y) * 0.5 * height as f32);
            assert!(
                (left.0 - x).abs() < 0.5 && (left.1 - y).abs() < 0.5,
                "z {z}: at {left:?}, formula ({x}, {y})"
            );
        }
    }
    assert_no_validation_errors(&ctx);
}

fn srgb_to_linear(v: u8) -> f32 {
    let c = f32::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(c: f32) -> u8 {
    let s = if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s.clamp(0.0, 1.0) * 255.0).round() as u8
}

#[test]
fn compositions_are_made_of_the_eye_images() {
    let ctx = context();
    let camera = StereoCamera::default();
    let scene = test_scene();
    let (w, h) = (160u32, 120u32);
    let pair = render(&ctx, Output::Pair, (w, h), true, &scene, &camera);
    let left = &render(&ctx, Output::Left, (w, h), true, &scene, &camera)[0];
    let right = &render(&ctx, Output::Right, (w, h), true, &scene, &camera)[0];
    assert!(max_difference(left, &pair[0]) <= 1 && max_difference(right, &pair[1]) <= 1);

    // Side by side at twice the width holds the two eye images at full size.
    let sbs = &render(&ctx, Output::SideBySide, (2 * w, h), true, &scene, &camera)[0];
    let top_bottom = &render(&ctx, Output::TopBottom, (w, 2 * h), true, &scene, &camera)[0];
    for y in 0..h {
        for x in 0..w {
            assert_eq!(sbs.pixel(x, y), pair[0].pixel(x, y));
            assert_eq!(sbs.pixel(x + w, y), pair[1].pixel(x, y));
            assert_eq!(top_bottom.pixel(x, y), pair[0].pixel(x, y));
            assert_eq!(top_bottom.pixel(x, y + h), pair[1].pixel(x, y));
        }
    }

    // The anaglyph: red is the left eye's luma, green and blue are the right eye's.
    let anaglyph = &render(&ctx, Output::Anaglyph, (w, h), true, &scene, &camera)[0];
    for y in (0..h).step_by(7) {
        for x in (0..w).step_by(7) {
            let [lr, lg, lb, _] = pair[0].pixel(x, y);
            let luma = 0.2126 * srgb_to_linear(lr)
                + 0.7152 * srgb_to_linear(lg)
                + 0.0722 * srgb_to_linear(lb);
            let [r, g, b, _] = anaglyph.pixel(x, y);
            let [_, rg, rb, _] = pair[1].pixel(x, y);
            assert!(r.abs_diff(linear_to_srgb(luma)) <= 2, "red at ({x}, {y})");
            assert!(
                g.abs_diff(rg) <= 1 && b.abs_diff(rb) <= 1,
                "cyan at ({x}, {y})"
            );
        }
    }
    assert_no_validation_errors(&ctx);
}

#[test]
fn impossible_sizes_are_refused_clearly() {
    let ctx = context();
    let try_size = |width, height, output| {
        OffscreenRenderer::new(
            &ctx,
            &OffscreenOptions {
                width,
                height,
                output,
                multiview: true,
            },
        )
        .err()
        .map(|e| e.to_string())
    };
    let zero = try_size(0, 100, Output::Mono).expect("zero width refused");
    assert!(
        zero.contains("0x100") && zero.contains("at least 1"),
        "{zero}"
    );
    let huge = try_size(1_000_000, 10, Output::Mono).expect("huge width refused");
    assert!(huge.contains("at most"), "{huge}");
    let odd = try_size(101, 50, Output::SideBySide).expect("odd side-by-side width refused");
    assert!(odd.contains("even width"), "{odd}");
    assert!(try_size(64, 48, Output::Mono).is_none());
    assert_no_validation_errors(&ctx);
}

#[test]
fn too_many_primitives_and_wrong_view_counts_are_errors() {
    let ctx = context();
    let mut renderer = OffscreenRenderer::new(
        &ctx,
        &OffscreenOptions {
            width: 32,
            height: 32,
            output: Output::Mono,
            multiview: true,
        },
    )
    .unwrap();
    let crowd = Scene {
        primitives: vec![solid(Shape::Sphere, Vec3::ZERO, Vec3::ONE, RED); MAX_PRIMITIVES + 1],
        ..Scene::default()
    };
    let error = renderer
        .render(&crowd, &StereoCamera::default())
        .unwrap_err();
    assert!(
        matches!(error, RenderError::TooManyPrimitives { .. }),
        "{error}"
    );
    let bad_camera = StereoCamera {
        zero_parallax_z: 10.0,
        ..StereoCamera::default()
    };
    let error = renderer.render(&test_scene(), &bad_camera).unwrap_err();
    assert!(
        error.to_string().contains("in front of the camera"),
        "{error}"
    );
    // The renderer still works after refusing.
    assert_eq!(
        renderer
            .render(&test_scene(), &StereoCamera::default())
            .unwrap()
            .len(),
        1
    );

    let linear = RendererOptions {
        color_format: ash::vk::Format::R16G16B16A16_SFLOAT,
        ..RendererOptions::default()
    };
    let error = Renderer::new(&ctx, &linear).err().expect("only 8-bit sRGB");
    assert!(
        matches!(error, RenderError::UnsupportedFormat(_)),
        "{error}"
    );
    let renderer = Renderer::new(&ctx, &RendererOptions::default()).unwrap();
    let target = EyeTarget::new(&ctx, 16, 16, 2, OUTPUT_FORMAT).unwrap();
    let error = ctx
        .one_shot(|cmd| renderer.record(cmd, &target, &test_scene(), &[Mat4::IDENTITY]))
        .unwrap_err();
    assert!(
        matches!(
            error,
            RenderError::ViewCountMismatch {
                views: 1,
                layers: 2
            }
        ),
        "{error}"
    );
    assert_no_validation_errors(&ctx);
}

#[test]
fn the_validation_counter_sees_a_misuse() {
    let ctx = context();
    assert_no_validation_errors(&ctx);
    // A zero-sized buffer is invalid usage (VUID-VkBufferCreateInfo-size-00912).
    let info = ash::vk::BufferCreateInfo::default()
        .size(0)
        .usage(ash::vk::BufferUsageFlags::VERTEX_BUFFER);
    // SAFETY: deliberately invalid create info; the buffer, if any, is destroyed at once.
    unsafe {
        if let Ok(buffer) = ctx.device().create_buffer(&info, None) {
            ctx.device().destroy_buffer(buffer, None);
        }
    }
    assert!(
        ctx.validation_errors() >= 1,
        "the messenger counted the error"
    );
}

#[test]
fn a_forced_device_that_does_not_exist_is_named() {
    let error = Context::new(&ContextOptions {
        device: Some("no-such-gpu".into()),
        ..ContextOptions::default()
    })
    .err()
    .expect("no such device");
    let message = error.to_string();
    assert!(
        message.contains("no-such-gpu") && message.contains("llvmpipe"),
        "{message}"
    );
}

/// The cube [-1, 1]³ as a skinned mesh (four vertices a face, flat normals), every vertex
/// bound to `joint`.
fn skinned_cube(ctx: &Context, joint: u16) -> std::sync::Arc<SkinnedMesh> {
    let (mut positions, mut normals, mut indices) = (Vec::new(), Vec::new(), Vec::new());
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            let (mut u, mut v) = (Vec3::ZERO, Vec3::ZERO);
            u[(axis + 1) % 3] = 1.0;
            v[(axis + 2) % 3] = 1.0;
            if sign < 0.0 {
                std::mem::swap(&mut u, &mut v);
            }
            let base = positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                positions.push((n + u * a + v * b).to_array());
                normals.push(n.to_array());
            }
            indices.extend([0, 1, 2, 0, 2, 3].map(|i| base + i));
        }
    }
    let count = positions.len();
    SkinnedMesh::new(
        ctx,
        &SkinnedMeshData {
            positions: &positions,
            normals: &normals,
            joints: &vec![[joint, 0, 0, 0]; count],
            weights: &vec![[1.0, 0.0, 0.0, 0.0]; count],
            indices: &indices,
        },
    )
    .expect("a skinned mesh")
}

/// A rigid motion as a dual quaternion (real, ½·t·real).
fn motion(rotation: glam::Quat, translation: Vec3) -> [[f32; 4]; 2] {
    let t = glam::Quat::from_xyzw(translation.x, translation.y, translation.z, 0.0);
    [rotation.to_array(), (t * rotation * 0.5).to_array()]
}

#[test]
fn a_skinned_mesh_moved_by_its_joint_draws_like_the_primitive_moved_so() {
    let ctx = context();
    let camera = StereoCamera::default();
    let rotation = glam::Quat::from_rotation_y(0.6) * glam::Quat::from_rotation_x(0.3);
    let place = Vec3::new(0.4, 1.1, -0.2);
    let expected = Scene {
        primitives: vec![Primitive {
            shape: Shape::Box,
            transform: Mat4::from_rotation_translation(rotation, place)
                * Mat4::from_scale(Vec3::splat(1.0)),
            color: RED,
        }],
        floor: None,
        ..Scene::default()
    };
    // The mesh's joint 1 carries the cube; joint 0 is unused but present.
    let skinned = Scene {
        skinned: vec![SkinnedDraw {
            mesh: skinned_cube(&ctx, 1),
            motions: vec![
                motion(glam::Quat::IDENTITY, Vec3::ZERO),
                motion(rotation, place),
            ],
            colors: vec![BLUE, RED],
            bounds: [place - Vec3::splat(1.8), place + Vec3::splat(1.8)],
        }],
        floor: None,
        ..Scene::default()
    };
    for multiview in [true, false] {
        let a = render(
            &ctx,
            Output::Pair,
            (200, 150),
            multiview,
            &expected,
            &camera,
        );
        let b = render(&ctx, Output::Pair, (200, 150), multiview, &skinned, &camera);
        for (a, b) in a.iter().zip(&b) {
            // The same formula on both sides: the same pixels.
            assert!(
                max_difference(a, b) <= 1,
                "multiview {multiview}: the skinned cube differs"
            );
        }
        // And the picture is not empty: the cube's colour is there.
        let red = b[0]
            .pixels
            .chunks_exact(4)
            .filter(|p| p[0] > 100 && p[2] < 60)
            .count();
        assert!(red > 500, "{red} red pixels");
    }
    assert_no_validation_errors(&ctx);
}

#[test]
fn skinned_draws_are_checked() {
    let ctx = context();
    let mesh = skinned_cube(&ctx, 3);
    assert_eq!(mesh.joint_count(), 4);
    let short = Scene {
        skinned: vec![SkinnedDraw {
            mesh: mesh.clone(),
            motions: vec![motion(glam::Quat::IDENTITY, Vec3::ZERO); 2],
            colors: vec![RED; 4],
            bounds: [Vec3::splat(-1.0), Vec3::splat(1.0)],
        }],
        ..Scene::default()
    };
    let mut renderer = OffscreenRenderer::new(
        &ctx,
        &OffscreenOptions {
            width: 64,
            height: 64,
            output: Output::Mono,
            multiview: true,
        },
    )
    .expect("a renderer");
    let error = renderer
        .render(&short, &StereoCamera::default())
        .expect_err("too few motions");
    assert!(error.to_string().contains("4 joints"), "{error}");
    let bad = SkinnedMesh::new(
        &ctx,
        &SkinnedMeshData {
            positions: &[[0.0; 3]; 3],
            normals: &[[0.0, 1.0, 0.0]; 3],
            joints: &[[0; 4]; 3],
            weights: &[[1.0, 0.0, 0.0, 0.0]; 3],
            indices: &[0, 1, 3],
        },
    )
    .expect_err("index 3 names no vertex");
    assert!(bad.to_string().contains("index 3"), "{bad}");
    assert_no_validation_errors(&ctx);
}
