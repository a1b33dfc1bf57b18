//! Renders on the real device (lavapipe in CI) with the validation layer on.

use glam::{Mat4, Vec3};
use render::*;

fn context() -> Context {
    Context::new(&ContextOptions {
        validation: true,
        ..ContextOptions::default()
    })
    .unwrap()
}

fn scene() -> Scene {
    Scene {
        primitives: vec![
            Primitive {
                shape: Shape::Box,
                transform: Mat4::from_translation(Vec3::new(-0.6, 1.0, 0.0))
                    * Mat4::from_rotation_y(0.5)
                    * Mat4::from_scale(Vec3::new(0.3, 0.6, 0.3)),
                color: [0.8, 0.1, 0.1, 1.0],
            },
            Primitive {
                shape: Shape::Sphere,
                transform: Mat4::from_translation(Vec3::new(0.6, 1.2, 0.0))
                    * Mat4::from_scale(Vec3::splat(0.4)),
                color: [0.1, 0.3, 0.9, 1.0],
            },
        ],
        ..Scene::default()
    }
}

fn write_png(path: &str, image: &RgbaImage) {
    let file = std::fs::File::create(path).unwrap();
    let mut encoder = png::Encoder::new(file, image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .unwrap()
        .write_image_data(&image.pixels)
        .unwrap();
}

#[test]
fn smoke() {
    let ctx = context();
    for output in [
        Output::Mono,
        Output::Pair,
        Output::Anaglyph,
        Output::SideBySide,
    ] {
        let mut r = OffscreenRenderer::new(
            &ctx,
            &OffscreenOptions {
                width: 320,
                height: 240,
                output,
                multiview: true,
            },
        )
        .unwrap();
        let images = r.render(&scene(), &StereoCamera::default()).unwrap();
        for (i, image) in images.iter().enumerate() {
            write_png(&format!("/tmp/smoke-{output:?}-{i}.png"), image);
        }
    }
    assert_eq!(ctx.validation_errors(), 0);
}
