//! The walking body's 1280×720 stereo pair (render + readback) in both looks, measured in one
//! run: the mannequin's instanced boxes and spheres against the smooth skin deformed in the
//! vertex shader. Figures: docs/BENCHMARKS.md, "Skin".
//!
//! As in stereo_pair.rs, lavapipe's "GPU" is the CPU, so the run also reports CPU time per frame
//! (all threads of this process), which other processes on a shared machine disturb less.
//!
//! Run: `cargo bench -p render --bench skin_pair` (on lavapipe: VK_DRIVER_FILES=…lvp_icd…).

use body::{Body, Part, Profile};
use criterion::Criterion;
use render::{
    Context, ContextOptions, OffscreenOptions, OffscreenRenderer, Output, Scene, SkinnedDraw,
    SkinnedMesh, SkinnedMeshData, StereoCamera,
};

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;
const COLOR: [f32; 4] = [0.62, 0.33, 0.22, 1.0];

fn skin_scenes(ctx: &Context, body: &Body) -> Vec<Scene> {
    let mesh = skin::skin_mesh(body);
    let gpu = SkinnedMesh::new(
        ctx,
        &SkinnedMeshData {
            positions: &mesh.positions,
            normals: &mesh.normals,
            joints: &mesh.joints,
            weights: &mesh.weights,
            indices: &mesh.indices,
        },
    )
    .expect("the skin uploads");
    let bind = skin::bind_pose(body);
    let clip = animation::Clip::seed_walk();
    (0..FRAMES)
        .map(|frame| {
            let mut posed = body.pose(&clip.sample_frame(frame, 20));
            let (motions, bounds) = skin::ground(&mesh, &bind, &mut posed);
            Scene {
                skinned: vec![SkinnedDraw {
                    mesh: gpu.clone(),
                    motions: motions.iter().map(|m| m.to_array()).collect(),
                    colors: vec![COLOR; Part::ALL.len()],
                    bounds,
                }],
                ..Scene::default()
            }
        })
        .collect()
}

#[path = "support/cpu_time.rs"]
mod cpu_time;
use cpu_time::cpu_seconds;
#[path = "support/walk.rs"]
mod walk;
use walk::{mannequin_walk, FRAMES};

fn main() {
    let ctx = Context::new(&ContextOptions::default()).expect("a Vulkan device");
    let body = Body::new(Profile::default().size);
    let camera = StereoCamera {
        camera_distance: StereoCamera::default().camera_distance * body.standing_height() / 2.6,
        ..StereoCamera::default()
    };
    let looks = [
        ("mannequin", mannequin_walk(&body, COLOR)),
        ("skin", skin_scenes(&ctx, &body)),
    ];
    let mut renderer = OffscreenRenderer::new(
        &ctx,
        &OffscreenOptions {
            width: WIDTH,
            height: HEIGHT,
            output: Output::Pair,
            multiview: true,
        },
    )
    .expect("renderer");
    let mut criterion = Criterion::default().sample_size(30).configure_from_args();
    {
        let mut group = criterion.benchmark_group(format!("walking pair {WIDTH}x{HEIGHT}"));
        for (look, scenes) in &looks {
            let mut frame = 0;
            group.bench_function(*look, |b| {
                b.iter(|| {
                    frame = (frame + 1) % scenes.len();
                    renderer
                        .render(&scenes[frame], &camera)
                        .expect("render")
                        .len()
                })
            });
        }
        group.finish();
    }
    criterion.final_summary();
    // The looks take turns, ten frames at a time, so a change in the machine's load falls on
    // both alike.
    const BLOCKS: usize = 40;
    const BLOCK: usize = 10;
    println!(
        "CPU time per frame (all threads), {} frames each, in turns of {BLOCK}:",
        BLOCKS * BLOCK
    );
    let mut seconds = vec![0.0; looks.len()];
    for block in 0..BLOCKS {
        for ((_, scenes), spent) in looks.iter().zip(&mut seconds) {
            let start = cpu_seconds();
            for frame in block * BLOCK..(block + 1) * BLOCK {
                renderer
                    .render(&scenes[frame % scenes.len()], &camera)
                    .expect("render");
            }
            *spent += cpu_seconds() - start;
        }
    }
    let per_frame: Vec<f64> = seconds
        .iter()
        .map(|s| s / (BLOCKS * BLOCK) as f64 * 1000.0)
        .collect();
    for ((look, _), ms) in looks.iter().zip(&per_frame) {
        println!("  {look:<10} {ms:7.2} ms");
    }
    println!("  skin / mannequin: {:.2}×", per_frame[1] / per_frame[0]);
}
