//! Inverse kinematics speed: a whole trial of the seed's walk (160 frames at 20 a second) on a
//! 1.75 m person, virtual markers with 5 mm of noise per coordinate, for each built-in set; one
//! thread. Divide by 160 for the time per frame (docs/BENCHMARKS.md).

use body::{Body, Profile};
use criterion::{criterion_group, criterion_main, Criterion};
use markers::MarkerSet;

#[path = "support/noisy_walk.rs"]
mod noisy_walk;
use noisy_walk::noisy_walk;

fn trial(c: &mut Criterion) {
    let profile = Profile::from_stature(1.75, "bench").expect("profile");
    let body = Body::new(profile.size.clone());
    for name in ["seed21", "gait2354"] {
        let set = MarkerSet::named_or_file(name).expect("set");
        let file = noisy_walk(&body, &set, 0);
        c.bench_function(&format!("ik walk 160 frames {name}"), |b| {
            b.iter(|| ik::solve_trial(&body, &profile.limits, &set, &file, |_| {}).expect("solve"))
        });
    }
}

criterion_group!(benches, trial);
criterion_main!(benches);
