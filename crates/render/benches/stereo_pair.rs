//! Render + readback of a 1280×720 stereo pair of the walking body, against the floor for that
//! work measured in the same run: clearing both eye images and reading them back with nothing
//! drawn. Multiview (one pass) against two passes. Figures: docs/BENCHMARKS.md, "Renderer".
//!
//! Criterion measures wall time. On lavapipe the "GPU" is the CPU, so on a shared machine wall
//! time swings with the load; the run therefore also reports CPU time per frame (all threads of
//! this process, from /proc/self/stat), which other processes disturb much less.
//!
//! Run: `cargo bench -p render --bench stereo_pair` (on lavapipe: VK_DRIVER_FILES=…lvp_icd…).

use criterion::Criterion;
use render::{
    Context, ContextOptions, OffscreenOptions, OffscreenRenderer, Output, Scene, StereoCamera,
};

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;

/// What one benchmark renders.
struct Case {
    label: String,
    renderer: OffscreenRenderer,
    /// `None`: the floor (nothing drawn); otherwise the walk's frames in turn.
    walk: Option<usize>,
}

fn cases(ctx: &Context) -> Vec<Case> {
    let mut cases = Vec::new();
    for (label, multiview) in [("multiview", true), ("two passes", false)] {
        for walk in [None, Some(0)] {
            let renderer = OffscreenRenderer::new(
                ctx,
                &OffscreenOptions {
                    width: WIDTH,
                    height: HEIGHT,
                    output: Output::Pair,
                    multiview,
                },
            )
            .expect("renderer");
            assert_eq!(
                renderer.uses_multiview(),
                multiview && ctx.device_info().multiview
            );
            let what = match walk {
                None => "floor: clear + readback",
                Some(_) => "walking body + readback",
            };
            cases.push(Case {
                label: format!("{what} ({label})"),
                renderer,
                walk,
            });
        }
    }
    cases
}

impl Case {
    fn run(&mut self, scenes: &[Scene], nothing: &Scene, camera: &StereoCamera) -> usize {
        let scene = match &mut self.walk {
            None => nothing,
            Some(frame) => {
                *frame = (*frame + 1) % scenes.len();
                &scenes[*frame]
            }
        };
        self.renderer.render(scene, camera).expect("render").len()
    }
}

#[path = "support/cpu_time.rs"]
mod cpu_time;
use cpu_time::cpu_seconds;
#[path = "support/walk.rs"]
mod walk;
use walk::mannequin_walk;

fn main() {
    let ctx = Context::new(&ContextOptions::default()).expect("a Vulkan device");
    let camera = StereoCamera::default();
    let scenes = mannequin_walk(
        &body::Body::new(body::Profile::default().size),
        [0.6, 0.3, 0.1, 1.0],
    );
    let nothing = Scene {
        primitives: Vec::new(),
        floor: None,
        ..Scene::default()
    };
    let mut cases = cases(&ctx);
    let mut criterion = Criterion::default().sample_size(30).configure_from_args();
    {
        let mut group = criterion.benchmark_group(format!("stereo pair {WIDTH}x{HEIGHT}"));
        for case in &mut cases {
            let label = case.label.clone();
            group.bench_function(label, |b| b.iter(|| case.run(&scenes, &nothing, &camera)));
        }
        group.finish();
    }
    criterion.final_summary();
    const FRAMES_TIMED: u32 = 300;
    println!("CPU time per frame (all threads), {FRAMES_TIMED} frames each:");
    for case in &mut cases {
        let start = cpu_seconds();
        for _ in 0..FRAMES_TIMED {
            case.run(&scenes, &nothing, &camera);
        }
        let per_frame = (cpu_seconds() - start) / f64::from(FRAMES_TIMED) * 1000.0;
        println!("  {:<40} {per_frame:7.2} ms", case.label);
    }
}
