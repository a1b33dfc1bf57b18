//! The trainee's body drawn by our renderer with each part coloured by how far its joint is
//! from the expert's: front and side views side by side, one PNG.

use animation::Clip;
use body::{Body, Part, PosedBody, PART_COUNT};
use glam::Vec3;
use render::{Context, ContextOptions, OffscreenOptions, OffscreenRenderer, Output, StereoCamera};

use crate::output::encode_png;
use crate::report::{heat_color_linear, HeatMap};
use crate::scene::{default_camera, painted_body_scene};

/// Each view's size in pixels.
const VIEW_WIDTH: u32 = 360;
const VIEW_HEIGHT: u32 = 480;
/// Deviations at or above this many degrees are drawn at the top of the scale, unless the
/// largest is smaller (then the scale ends there, so the worst part still stands out).
const SCALE_CAP_DEG: f64 = 30.0;
const SCALE_FLOOR_DEG: f64 = 5.0;

/// The picture of `clip` at `frame` on `body`, parts coloured by `part_deviations` (degrees).
pub fn draw(
    body: &Body,
    clip: &Clip,
    frame: usize,
    pose_of: &'static str,
    part_deviations: &[f64; PART_COUNT],
    device: Option<String>,
) -> anyhow::Result<HeatMap> {
    let largest = part_deviations.iter().copied().fold(0.0, f64::max);
    let scale_max_deg = largest.clamp(SCALE_FLOOR_DEG, SCALE_CAP_DEG);
    let colors: [[f32; 4]; PART_COUNT] =
        std::array::from_fn(|part| heat_color_linear(part_deviations[part] / scale_max_deg));
    let rate = clip.frame_rate.unwrap_or(1);
    let mut posed = PosedBody::default();
    body.pose_into_grounded(
        &clip.sample_frame(frame as u64, rate),
        clip.ground,
        &mut posed,
    );
    let base = posed.joint_position(Part::Base);
    let centre = Vec3::new(base.x, 0.0, base.z);
    let scene = painted_body_scene(body, &posed, centre, |part, _| colors[part.index()]);
    let ctx = Context::new(&ContextOptions {
        device,
        ..ContextOptions::default()
    })?;
    let mut renderer = OffscreenRenderer::new(
        &ctx,
        &OffscreenOptions {
            width: VIEW_WIDTH,
            height: VIEW_HEIGHT,
            output: Output::Mono,
            multiview: false,
        },
    )?;
    let camera = default_camera(body.standing_height(), centre);
    let mut views = Vec::new();
    for turn_deg in [0.0, 90.0] {
        let images = renderer.render(&scene, &StereoCamera { turn_deg, ..camera })?;
        views.push(images[0].pixels.clone());
    }
    let width = VIEW_WIDTH * 2;
    let pixels = side_by_side(&views[0], &views[1], VIEW_WIDTH as usize);
    let errors = ctx.validation_errors();
    if errors > 0 {
        anyhow::bail!("the Vulkan validation layer reported {errors} error(s), logged above");
    }
    let mut parts: Vec<(String, f64)> = Part::ALL
        .into_iter()
        .map(|p| (p.name().to_string(), part_deviations[p.index()]))
        .collect();
    parts.sort_by(|a, b| b.1.total_cmp(&a.1));
    Ok(HeatMap {
        png: encode_png(width, VIEW_HEIGHT, &pixels)?,
        width,
        height: VIEW_HEIGHT,
        pose_of,
        scale_max_deg,
        parts,
    })
}

/// Two RGBA images of the same size, left beside right.
fn side_by_side(left: &[u8], right: &[u8], width: usize) -> Vec<u8> {
    let row = width * 4;
    left.chunks_exact(row)
        .zip(right.chunks_exact(row))
        .flat_map(|(l, r)| l.iter().chain(r).copied())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_are_joined_row_by_row() {
        // Two 1×2 images: rows a0/a1 and b0/b1 become a0 b0 / a1 b1.
        let left = [1, 1, 1, 1, 2, 2, 2, 2];
        let right = [3, 3, 3, 3, 4, 4, 4, 4];
        assert_eq!(
            side_by_side(&left, &right, 1),
            [1, 1, 1, 1, 3, 3, 3, 3, 2, 2, 2, 2, 4, 4, 4, 4]
        );
    }
}
