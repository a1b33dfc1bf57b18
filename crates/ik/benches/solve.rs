//! Inverse kinematics speed: a whole trial of the seed's walk (160 frames at 20 a second) on a
//! 1.75 m person, virtual markers with 5 mm of noise per coordinate, for each built-in set; one
//! thread. Divide by 160 for the time per frame (docs/BENCHMARKS.md).

use animation::Clip;
use body::{Body, Ground, PosedBody, Profile};
use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec3;
use markers::{MarkerSet, Markers};

fn noisy_walk(body: &Body, set: &MarkerSet) -> Markers {
    let clip = Clip::seed_walk();
    let posed: Vec<PosedBody> = (0..clip.frame_count(20, 1))
        .map(|f| {
            let mut out = PosedBody::default();
            body.pose_into_grounded(&clip.sample_frame(f, 20), Ground::Capture, &mut out);
            out
        })
        .collect();
    let clean = set.place(body).record(&posed, 20.0);
    // A cheap deterministic jitter of ±5 mm per coordinate.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut jitter = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        ((state >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.01
    };
    let positions = (0..clean.frame_count())
        .flat_map(|f| clean.frame(f).to_vec())
        .map(|p| p + Vec3::new(jitter(), jitter(), jitter()))
        .collect();
    Markers::new(clean.names.clone(), 20.0, clean.times.clone(), positions)
}

fn trial(c: &mut Criterion) {
    let profile = Profile::from_stature(1.75, "bench").expect("profile");
    let body = Body::new(profile.size.clone());
    for name in ["seed21", "gait2354"] {
        let set = MarkerSet::named_or_file(name).expect("set");
        let file = noisy_walk(&body, &set);
        c.bench_function(&format!("ik walk 160 frames {name}"), |b| {
            b.iter(|| ik::solve_trial(&body, &profile.limits, &set, &file, |_| {}).expect("solve"))
        });
    }
}

criterion_group!(benches, trial);
criterion_main!(benches);
