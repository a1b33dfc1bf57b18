//! Pose evaluation: clip sampling + forward kinematics + ground contact, per frame of the seed's
//! walk, with the posed body's storage reused as the viewer does; and with the drawable
//! primitives placed too.

use animation::Clip;
use body::{Body, BodySize, PosedBody};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;

fn pose_evaluation(c: &mut Criterion) {
    let clip = Clip::seed_walk();
    let body = Body::new(BodySize::default());
    let frames_per_second = 20;
    let cycle = clip.frame_count(frames_per_second, 1);
    let mut group = c.benchmark_group("pose");
    group.throughput(Throughput::Elements(1));
    group.bench_function("sample", |b| {
        let mut frame = 0;
        b.iter(|| {
            frame = (frame + 1) % cycle;
            black_box(clip.sample_frame(black_box(frame), frames_per_second))
        })
    });
    group.bench_function("sample+kinematics+ground", |b| {
        let mut posed = PosedBody::default();
        body.pose_into(&clip.sample_frame(0, frames_per_second), &mut posed);
        let mut frame = 0;
        b.iter(|| {
            frame = (frame + 1) % cycle;
            let pose = clip.sample_frame(black_box(frame), frames_per_second);
            body.pose_into(&pose, &mut posed);
            black_box(posed.base_y)
        })
    });
    // What the renderer also needs each frame: the 29 primitives placed in the world.
    group.bench_function("sample+kinematics+ground+placement", |b| {
        let mut posed = PosedBody::default();
        let mut placed = Vec::with_capacity(body.part_primitives().len());
        let mut frame = 0;
        b.iter(|| {
            frame = (frame + 1) % cycle;
            let pose = clip.sample_frame(black_box(frame), frames_per_second);
            body.pose_into(&pose, &mut posed);
            placed.clear();
            placed.extend(body.place_primitives(&posed));
            black_box(placed.len())
        })
    });
    group.finish();
}

criterion_group!(benches, pose_evaluation);
criterion_main!(benches);
