//! Pose evaluation: clip sampling + forward kinematics + ground contact, per frame of the seed's
//! walk, with the posed body's storage reused as the viewer does; and with the drawable
//! primitives placed too. Then the same for a capture-like clip: every joint turning about all
//! three axes, the root travelling, one key per frame at 120 Hz, grounded at its own height.

use animation::{Clip, Keyframe, Repeat};
use body::{Body, BodySize, Ground, Part, Pose, PosedBody};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::Vec3;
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

/// Four seconds of smooth 3-axis motion on every part, as a retargeted capture gives.
fn capture_like_clip() -> Clip {
    let keys = (0..480)
        .map(|frame| {
            let t = frame as f32 / 120.0;
            let mut pose = Pose::default();
            for part in Part::ALL {
                let phase = part.index() as f32;
                pose.rotations[part.index()] = Vec3::new(
                    25.0 * (t * 6.0 + phase).sin(),
                    10.0 * (t * 4.0 + 2.0 * phase).cos(),
                    8.0 * (t * 5.0 - phase).sin() + 0.5,
                );
            }
            pose.translation = Vec3::new(0.05 * t.sin(), 0.02 * (t * 3.0).cos(), 1.3 * t);
            Keyframe { time: t, pose }
        })
        .collect();
    Clip {
        name: "capture-like".into(),
        repeat: Repeat::Once,
        keys,
        frame_rate: Some(120),
        ground: Ground::Capture,
    }
}

fn capture_pose_evaluation(c: &mut Criterion) {
    let clip = capture_like_clip();
    let body = Body::new(BodySize::default());
    let frames = clip.frame_count(120, 1);
    let mut group = c.benchmark_group("capture pose");
    group.throughput(Throughput::Elements(1));
    group.bench_function("sample+kinematics+ground", |b| {
        let mut posed = PosedBody::default();
        let mut frame = 0;
        b.iter(|| {
            frame = (frame + 1) % frames;
            let pose = clip.sample_frame(black_box(frame), 120);
            body.pose_into_grounded(&pose, Ground::Capture, &mut posed);
            black_box(posed.base_y)
        })
    });
    group.finish();
}

criterion_group!(benches, pose_evaluation, capture_pose_evaluation);
criterion_main!(benches);
